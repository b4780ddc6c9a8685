#include "fitting/latent_fit.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <glog/logging.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
#include "denoise/denoise_result_assembly.h"
#include "fitting/latent_fit_terms.h"
#include "motion/motion_state.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// Dense BFGS stores n^2 doubles: 8192 parameters = 0.5 GB (a 1-s clip at cpu size has 1575).
constexpr int kMaxBfgsParameters = 8192;

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// z_t = mu_p(z_{<t}, x0) for t = 1..T: the prior's most likely latent path (no sampling).
torch::Tensor PriorMeanRollout(MotionDvae& dvae, const torch::Tensor& x0, int64_t T) {
  LstmState s = dvae->decoder()->Initial(x0);
  std::vector<torch::Tensor> zs;
  for (int64_t t = 0; t < T; ++t) {
    const GaussianParams p = dvae->prior()->forward(s.h);
    zs.push_back(p.mu);
    s = dvae->decoder()->Step(p.mu, s);
  }
  return torch::stack(zs, 1);
}

nlohmann::ordered_json TermsJson(const LatentFitTerms& t) {
  nlohmann::ordered_json j;
  j["data_initial"] = t.data_initial;
  j["data_motion"] = t.data_motion;
  j["motion_prior"] = t.motion_prior;
  return j;
}

}  // namespace

void LatentFitOptions::Validate(const std::string& where) const {
  if (max_iterations < 0) throw MakeError(where, "iterations must be >= 0, got ", max_iterations);
  if (!(time_budget_s >= 0)) throw MakeError(where, "time budget must be >= 0 seconds, got ", time_budget_s);
  if (lbfgs_memory < 1) throw MakeError(where, "L-BFGS memory must be >= 1, got ", lbfgs_memory);
  if (!(function_tolerance >= 0)) throw MakeError(where, "function tolerance must be >= 0");
  if (stride < 1) throw MakeError(where, "window stride must be >= 1, got ", stride);
  ParseLineSearchDirection(line_search, where);
}

LatentWarmStart ParseLatentWarmStart(const std::string& name, const std::string& where) {
  if (name == "regression") return LatentWarmStart::kRegression;
  if (name == "prior") return LatentWarmStart::kPrior;
  throw MakeError(where, "unknown warm start '", name, "' (regression or prior)");
}

std::string LatentWarmStartName(LatentWarmStart w) {
  return w == LatentWarmStart::kRegression ? "regression" : "prior";
}

ceres::LineSearchDirectionType ParseLineSearchDirection(const std::string& name, const std::string& where) {
  if (name == "lbfgs") return ceres::LBFGS;
  if (name == "bfgs") return ceres::BFGS;
  if (name == "steepest") return ceres::STEEPEST_DESCENT;
  throw MakeError(where, "unknown line search direction '", name, "' (lbfgs, bfgs or steepest)");
}

std::string LatentFitSummary::OneLine() const {
  std::ostringstream s;
  s << "latent fit: " << windows << " window(s), " << parameters << " parameters, warm start " << warm_start
    << ", " << line_search << ": cost " << initial_cost << " -> " << final_cost << " in " << iterations
    << " iterations (" << gradient_evaluations << " gradients), " << solve_seconds << " s, " << termination
    << " (" << message << ")";
  return s.str();
}

std::string LatentFitSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["mode"] = "optimize";
  j["warm_start"] = warm_start;
  j["line_search"] = line_search;
  j["windows"] = windows;
  j["parameters"] = parameters;
  j["iterations"] = iterations;
  j["cost_evaluations"] = cost_evaluations;
  j["gradient_evaluations"] = gradient_evaluations;
  j["initial_cost"] = initial_cost;
  j["final_cost"] = final_cost;
  j["initial_terms"] = TermsJson(initial_terms);
  j["final_terms"] = TermsJson(final_terms);
  j["termination"] = termination;
  j["message"] = message;
  j["warm_start_seconds"] = warm_start_seconds;
  j["solve_seconds"] = solve_seconds;
  return j.dump(2) + "\n";
}

void WarmStartLatents(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                      LatentWarmStart warm_start, torch::Tensor* x0, torch::Tensor* z) {
  torch::NoGradGuard no_grad;
  model->eval();
  if (warm_start == LatentWarmStart::kRegression) {
    const DenoiserOutput out = model->Forward(batch, false);
    *x0 = out.x0.mu;
    *z = out.z;  // = mu_q without sampling
    return;
  }
  MotionDvae dvae = model->dvae();
  const auto dtype = dvae->parameters().front().scalar_type();
  const auto first = batch.states.select(1, 0).to(dtype);
  const auto pad = torch::zeros({first.size(0), StateLayout::kJoints.size}, first.options());
  // The IK state's joint slots replaced by M_beta of its parameters, as the fit keeps them.
  const auto params = first.narrow(1, 0, LatentFitProblem::kX0Parameters);
  *x0 = torch::cat({params, StateJointsCm(body, torch::cat({params, pad}, 1), batch.betas)}, 1);
  *z = PriorMeanRollout(dvae, *x0, batch.states.size(1) - 1);
}

LatentFitResult FitClipLatents(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                               const LatentFitOptions& options) {
  options.Validate("latent fit options");
  const DenoiserConfig& config = model->config();
  if (!(config.noise_prior_lambda > 1)) {
    throw MakeError("optimize", "needs the denoiser's noise_prior_lambda > 1 (finite E[v]), got ",
                    config.noise_prior_lambda);
  }
  LatentNoiseModel noise{config.noise_prior_lambda, config.noise_prior_scale_cm};
  LatentFitResult result;
  LatentFitSummary& s = result.summary;
  s.warm_start = LatentWarmStartName(options.warm_start);
  s.line_search = options.line_search;

  const auto t0 = std::chrono::steady_clock::now();
  torch::Tensor x0, z;
  WarmStartLatents(model, body, batch, options.warm_start, &x0, &z);
  s.warm_start_seconds = SecondsSince(t0);

  // GradientProblem owns the function; `problem` stays valid as long as `gradient_problem`.
  auto* problem = new LatentFitProblem(model->dvae(), body, batch, noise);
  ceres::GradientProblem gradient_problem(problem);
  if (options.line_search == "bfgs" && problem->NumParameters() > kMaxBfgsParameters) {
    throw MakeError("latent fit", "bfgs keeps a dense inverse Hessian: ", problem->NumParameters(),
                    " parameters (", problem->windows(), " windows) exceed its limit of ",
                    kMaxBfgsParameters, "; use lbfgs");
  }
  std::vector<double> params = problem->Pack(x0, z);
  s.windows = problem->windows();
  s.parameters = problem->NumParameters();
  s.initial_terms = problem->Terms(params.data());

  ceres::GradientProblemSolver::Options o;
  o.line_search_direction_type = ParseLineSearchDirection(options.line_search, "latent fit options");
  o.max_lbfgs_rank = options.lbfgs_memory;
  o.use_approximate_eigenvalue_bfgs_scaling = options.eigenvalue_scaling;
  o.max_num_iterations = options.max_iterations;
  if (options.time_budget_s > 0) o.max_solver_time_in_seconds = options.time_budget_s;
  o.function_tolerance = options.function_tolerance;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary cs;
  {
    // One solve sees only the first-order function; the model's modules stay frozen.
    torch::AutoGradMode enable_grad(true);
    ceres::Solve(o, gradient_problem, params.data(), &cs);
  }
  s.iterations = cs.iterations.empty() ? 0 : static_cast<int>(cs.iterations.size()) - 1;
  s.cost_evaluations = cs.num_cost_evaluations;
  s.gradient_evaluations = cs.num_gradient_evaluations;
  s.initial_cost = s.initial_terms.total();
  s.termination = ceres::TerminationTypeToString(cs.termination_type);
  s.message = cs.message;
  s.solve_seconds = cs.total_time_in_seconds;
  if (!cs.IsSolutionUsable()) params = problem->Pack(x0, z);  // keep the warm start
  s.final_terms = problem->Terms(params.data());
  s.final_cost = s.final_terms.total();
  result.decoded = problem->Decode(params.data());
  if (options.log) LOG(INFO) << s.OneLine();
  return result;
}

DenoiseResult OptimizeDenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                                  const LatentFitOptions& options, LatentFitSummary* summary) {
  CheckModelMatchesBody(model, body, clip.name);
  const ClipWindows w = MakeClipWindows(clip, model->config().window, options.stride, true);
  const LatentFitResult fit = FitClipLatents(model, body, w.batch, options);
  if (summary) *summary = fit.summary;
  torch::NoGradGuard no_grad;
  const auto dtype = fit.decoded.joints.scalar_type();
  const auto y = w.batch.y.to(dtype);
  const auto v = StudentTPosteriorNoiseMean(y - fit.decoded.joints, model->config().noise_prior_lambda,
                                            model->config().noise_prior_scale_cm);
  WindowEstimates e;
  e.states = fit.decoded.states;
  e.decoded = fit.decoded.joints;
  e.variance = v.reshape({v.size(0), v.size(1), 22, 3}).mean(-1);
  const TemporalFusionOptions fusion = FusionOptionsOf(model->config());
  if (fusion.PerFrame()) {  // else the temporal fusion replaces it
    e.fused = FuseEstimate(fit.decoded.joints, y, w.batch.mask.to(dtype), v, model->config().decoder_variance_cm2);
  }
  return AssembleDenoiseResult(clip, w, e, fusion);
}

DenoiseResult OptimizeDenoise(MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                              const std::string& where, const LatentFitOptions& options,
                              LatentFitSummary* summary) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromObservation(obs, body, where, ResolveIkOptions(options.ik, model->config()));
  return FinishObservationResult(OptimizeDenoiseClip(model, body, clip, options, summary), obs, where);
}

DenoiseResult OptimizeDenoiseSequence(MotionDenoiser& model, const BodyModel& body, const MotionSequence& seq,
                                      const std::string& where, const LatentFitOptions& options,
                                      LatentFitSummary* summary) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromSequence(seq, body, where);
  return FinishSequenceResult(OptimizeDenoiseClip(model, body, clip, options, summary), seq);
}

}  // namespace mdvae
