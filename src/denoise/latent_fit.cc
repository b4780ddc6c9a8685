#include "denoise/latent_fit.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <glog/logging.h>

#include <chrono>

#include "common/error.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/internal/latent_fit_densities.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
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

}  // namespace

void WarmStartLatents(const MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                      LatentWarmStart warm_start, torch::Tensor* x0, torch::Tensor* z) {
  torch::NoGradGuard no_grad;
  if (warm_start == LatentWarmStart::kRegression) {
    // LibTorch's module calls are not const; a posterior-mean pass without gradients changes
    // nothing in the model (no layer of it depends on the train/eval mode).
    MotionDenoiser reader = model;
    const DenoiserOutput out = reader->Forward(batch, /*sample=*/false);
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

LatentFitResult FitClipLatents(const MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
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
  s.warm_start = options.warm_start;

  const auto t0 = std::chrono::steady_clock::now();
  torch::Tensor x0, z;
  WarmStartLatents(model, body, batch, options.warm_start, &x0, &z);
  s.warm_start_seconds = SecondsSince(t0);

  // GradientProblem owns the function; `problem` stays valid as long as `gradient_problem`.
  auto* problem = new LatentFitProblem(model->dvae(), body, batch, noise);
  ceres::GradientProblem gradient_problem(problem);
  if (options.solver.line_search_direction_type == ceres::BFGS && problem->NumParameters() > kMaxBfgsParameters) {
    throw MakeError("latent fit", "bfgs keeps a dense inverse Hessian: ", problem->NumParameters(),
                    " parameters (", problem->windows(), " windows) exceed its limit of ",
                    kMaxBfgsParameters, "; use lbfgs");
  }
  std::vector<double> params = problem->Pack(x0, z);
  s.windows = problem->windows();
  s.parameters = problem->NumParameters();
  s.initial_terms = problem->Terms(params.data());
  {
    // One solve sees only the first-order function; the model's modules stay frozen.
    torch::AutoGradMode enable_grad(true);
    ceres::Solve(options.solver, gradient_problem, params.data(), &s.solver);
  }
  s.initial_cost = s.initial_terms.total();
  if (!s.solver.IsSolutionUsable()) params = problem->Pack(x0, z);  // keep the warm start
  s.final_terms = problem->Terms(params.data());
  s.final_cost = s.final_terms.total();
  result.decoded = problem->Decode(params.data());
  if (options.log) LOG(INFO) << s.OneLine();
  return result;
}

DenoiseResult OptimizeDenoiseClip(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                                  const DenoiseOptions& options, const InferenceOptions& inference,
                                  LatentFitSummary* summary) {
  const ClipWindows w = MakeClipWindows(clip, model->config().window, options.stride, true);
  const LatentFitResult fit = FitClipLatents(model, body, w.batch, options.latent_fit);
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
  const TemporalFusionOptions fusion = FusionOptionsOf(inference);
  if (fusion.PerFrame()) {  // else the temporal fusion replaces it
    e.fused = FuseEstimate(fit.decoded.joints, y, w.batch.mask.to(dtype), v, inference.decoder_variance_cm2);
  }
  return AssembleDenoiseResult(clip, w, e, fusion);
}

}  // namespace mdvae
