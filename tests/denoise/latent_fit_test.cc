// Optimisation mode: the objective's terms (closed forms, the Student-t as the marginal of the
// inverse-gamma noise model), the LibTorch gradient against Ceres's numeric differentiation
// (double precision), the mask, recovery of a clip sampled from the prior, and the options'
// error messages.
#include <ceres/gradient_problem.h>
#include <ceres/numeric_diff_first_order_function.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "denoise/observation_clip.h"
#include "denoise/state_joints.h"
#include "denoise/latent_fit.h"
#include "denoise/latent_fit_problem.h"
#include "denoise/internal/latent_fit_densities.h"
#include "motion/motion_state.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

using denoise_test::SyntheticMotion;
using denoise_test::TinyDenoiser;

const BodyModel& DoubleBody() {
  static const BodyModel body(MakeOpenBody(), torch::kFloat64);
  return body;
}

// The tiny denoiser in double precision with a normaliser centred on a real pose, so that
// random weights decode plausible bodies (the identity normaliser decodes near-zero 6D blocks).
MotionDenoiser DoubleDenoiser(int seed = 1) {
  MotionDenoiser model = TinyDenoiser(seed);
  const auto states = StateFromSequence(SyntheticMotion(20), DoubleBody(), torch::kFloat64);
  StateStatistics stats;
  stats.mean = states.mean(0);
  stats.std = torch::full({StateLayout::kDim}, 3.0, torch::kFloat64);
  model->dvae()->SetStateStatistics(stats);
  model->to(torch::kFloat64);
  model->eval();
  return model;
}

// Windows of a synthetic clip (L = 7 frames, tiny T = 6), converted to double.
ClipWindows DoubleWindows(int64_t frames, int64_t stride) {
  ObservationClip clip = ClipFromSequence(SyntheticMotion(frames), DoubleBody(), "synthetic");
  ClipWindows w = MakeClipWindows(clip, 6, stride, true);
  w.batch.states = w.batch.states.to(torch::kFloat64);
  w.batch.y = w.batch.y.to(torch::kFloat64);
  w.batch.mask = w.batch.mask.to(torch::kFloat64);
  return w;
}

TEST(LatentFitTermsTest, ClosedForms) {
  const auto r = torch::tensor({3.0, -1.0, 0.0}, torch::kFloat64);
  const auto m = torch::tensor({1.0, 1.0, 0.0}, torch::kFloat64);
  const auto rho = StudentTNegLogLikelihood(r, m, 2.0, 1.0);
  EXPECT_NEAR(rho[0].item<double>(), 1.5 * std::log(5.5), 1e-12);
  EXPECT_NEAR(rho[1].item<double>(), 1.5 * std::log(1.5), 1e-12);
  EXPECT_EQ(rho[2].item<double>(), 0.0);
  // lambda = 4, s = 2: 2.5 log(1 + 9 / 16).
  EXPECT_NEAR(StudentTNegLogLikelihood(r, m, 4.0, 2.0)[0].item<double>(), 2.5 * std::log(25.0 / 16.0), 1e-12);
  // E[v | r] = (lambda s^2 + r^2) / (lambda - 1).
  EXPECT_NEAR(StudentTPosteriorNoiseMean(r, 2.0, 1.0)[0].item<double>(), 11.0, 1e-12);
  EXPECT_NEAR(StudentTPosteriorNoiseMean(r, 4.0, 2.0)[0].item<double>(), 25.0 / 3.0, 1e-12);
  const auto z = torch::tensor({1.0}, torch::kFloat64), mu = torch::tensor({0.5}, torch::kFloat64);
  const auto lv = torch::tensor({std::log(0.25)}, torch::kFloat64);
  EXPECT_NEAR(GaussianNegLogDensity(z, mu, lv).item<double>(), 0.5 * (std::log(0.25) + 0.25 / 0.25), 1e-12);
}

// -log of int N(r; 0, v) IG(v; lambda/2, lambda s^2/2) dv by quadrature over log v.
double MarginalNegLog(double r, double lambda, double s) {
  const double a = lambda / 2, b = lambda * s * s / 2;
  double sum = 0;
  const int n = 40000;
  const double lo = -14, hi = 14, h = (hi - lo) / n;
  for (int i = 0; i <= n; ++i) {
    const double u = lo + i * h, v = std::exp(u);
    const double log_ig = a * std::log(b) - std::lgamma(a) - (a + 1) * u - b / v;
    const double log_n = -0.5 * std::log(2 * M_PI * v) - r * r / (2 * v);
    sum += (i == 0 || i == n ? 0.5 : 1.0) * std::exp(log_ig + log_n + u);  // dv = v du
  }
  return -std::log(sum * h);
}

TEST(LatentFitTermsTest, StudentTIsTheInverseGammaMarginal) {
  for (const double lambda : {2.0, 5.0}) {
    for (const double s : {1.0, 2.5}) {
      const auto r = torch::tensor({0.3, 4.0}, torch::kFloat64);
      const auto rho = StudentTNegLogLikelihood(r, torch::ones_like(r), lambda, s);
      // The dropped constant cancels in a difference.
      EXPECT_NEAR(rho[1].item<double>() - rho[0].item<double>(),
                  MarginalNegLog(4.0, lambda, s) - MarginalNegLog(0.3, lambda, s), 1e-6)
          << "lambda " << lambda << " s " << s;
    }
  }
}

TEST(LatentFitTermsTest, MaskedNanCarriesNothing) {
  auto r = torch::tensor({1.0, std::nan("")}, torch::kFloat64).requires_grad_(true);
  const auto m = torch::tensor({1.0, 0.0}, torch::kFloat64);
  const auto total = StudentTNegLogLikelihood(r, m, 2.0, 1.0).sum();
  total.backward();
  EXPECT_NEAR(total.item<double>(), 1.5 * std::log(1.5), 1e-12);
  EXPECT_TRUE(torch::isfinite(r.grad()).all().item<bool>());
  EXPECT_EQ(r.grad()[1].item<double>(), 0.0);
}

// Two windows, T = 6, Z = 4: 2 * (135 + 24) parameters.
constexpr int kGradParams = 2 * (135 + 6 * 4);

struct ProblemCost {
  const LatentFitProblem* problem;
  bool operator()(const double* x, double* cost) const { return problem->Evaluate(x, cost, nullptr); }
};

std::vector<double> PerturbedWarmStart(MotionDenoiser& model, const LatentFitProblem& problem,
                                       const DenoiserBatch& batch) {
  torch::Tensor x0, z;
  WarmStartLatents(model, DoubleBody(), batch, LatentWarmStart::kRegression, &x0, &z);
  torch::manual_seed(7);
  std::vector<double> p = problem.Pack(x0, z);
  for (double& v : p) v += 0.3 * torch::randn({1}, torch::kFloat64).item<double>();
  return p;
}

TEST(LatentFitProblemTest, GradientMatchesCeresNumericDiff) {
  MotionDenoiser model = DoubleDenoiser();
  ClipWindows w = DoubleWindows(10, 3);
  ASSERT_EQ(w.batch.y.size(0), 2);
  w.batch.mask[0][2].narrow(0, 6, 9).fill_(0.0);  // a few joints unobserved
  const LatentFitProblem problem(model->dvae(), DoubleBody(), w.batch, LatentNoiseModel{2.0, 1.5});
  ASSERT_EQ(problem.NumParameters(), kGradParams);
  const std::vector<double> p = PerturbedWarmStart(model, problem, w.batch);

  double cost = 0, numeric_cost = 0;
  std::vector<double> grad(kGradParams), numeric(kGradParams);
  ASSERT_TRUE(problem.Evaluate(p.data(), &cost, grad.data()));
  // Ceres's default relative step (1e-6) leaves rounding of order ulp(cost) / (2e-6 |x|), ~1e-5 for
  // the small latents here; 1e-5 keeps both rounding and truncation near 1e-6.
  ceres::NumericDiffOptions nd_options;
  nd_options.relative_step_size = 1e-5;
  ceres::NumericDiffFirstOrderFunction<ProblemCost, ceres::CENTRAL, kGradParams> nd(
      new ProblemCost{&problem}, ceres::TAKE_OWNERSHIP, nd_options);
  ASSERT_TRUE(nd.Evaluate(p.data(), &numeric_cost, numeric.data()));
  EXPECT_DOUBLE_EQ(cost, numeric_cost);
  const LatentFitTerms t = problem.Terms(p.data());
  EXPECT_NEAR(t.total(), cost, 1e-9 * std::abs(cost));
  EXPECT_GT(t.data_initial, 0);
  EXPECT_GT(t.data_motion, 0);
  double max_abs = 0;
  for (int i = 0; i < kGradParams; ++i) {
    max_abs = std::max(max_abs, std::abs(grad[i]));
    EXPECT_NEAR(grad[i], numeric[i], 1e-5 * std::max(1.0, std::abs(numeric[i]))) << "parameter " << i;
  }
  EXPECT_GT(max_abs, 1e-3);  // not a vacuous comparison
}

TEST(LatentFitProblemTest, MaskedOrNanObservationChangesNothing) {
  MotionDenoiser model = DoubleDenoiser();
  const ClipWindows w = DoubleWindows(10, 3);
  auto evaluate = [&](const DenoiserBatch& b, const std::vector<double>& p, std::vector<double>* g) {
    const LatentFitProblem problem(model->dvae(), DoubleBody(), b, LatentNoiseModel{});
    double cost = 0;
    g->assign(problem.NumParameters(), 0.0);
    EXPECT_TRUE(problem.Evaluate(p.data(), &cost, g->data()));
    return cost;
  };
  const LatentFitProblem reference(model->dvae(), DoubleBody(), w.batch, LatentNoiseModel{});
  const std::vector<double> p = PerturbedWarmStart(model, reference, w.batch);

  DenoiserBatch masked = w.batch;
  masked.y = w.batch.y.clone();
  masked.mask = w.batch.mask.clone();
  masked.mask[1][4].narrow(0, 3, 3).fill_(0.0);  // joint 1 of frame 4, window 1
  masked.y[1][4][3] = 1e4;
  DenoiserBatch nan = masked;
  nan.y = masked.y.clone();
  nan.y[1][4].narrow(0, 3, 3).fill_(std::nan(""));
  DenoiserBatch nan_unmasked = w.batch;  // NaN with mask 1: not finite, so unobserved as well
  nan_unmasked.y = nan.y;

  std::vector<double> g_masked, g_nan, g_nan_unmasked, g_full;
  const double c_masked = evaluate(masked, p, &g_masked);
  const double c_nan = evaluate(nan, p, &g_nan);
  const double c_nan_unmasked = evaluate(nan_unmasked, p, &g_nan_unmasked);
  const double c_full = evaluate(w.batch, p, &g_full);
  EXPECT_TRUE(std::isfinite(c_nan));
  EXPECT_EQ(c_masked, c_nan);
  EXPECT_EQ(c_masked, c_nan_unmasked);
  EXPECT_EQ(g_masked, g_nan);
  EXPECT_EQ(g_masked, g_nan_unmasked);
  EXPECT_NE(c_masked, c_full);  // the entry did carry a term when observed
}

double RmsCm(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).square().mean().sqrt().item<double>();
}

TEST(LatentFitTest, RecoversAClipSampledFromThePrior) {
  MotionDenoiser model = DoubleDenoiser(2);
  const ClipWindows w = DoubleWindows(7, 3);  // one window of 7 frames
  const BodyModel& body = DoubleBody();
  // Ground truth: x0 from the synthetic clip (joint slots = M_beta), z drawn from the prior.
  const auto x0_params = w.batch.states.select(1, 0).narrow(1, 0, 135);
  const auto pad = torch::zeros({1, 66}, torch::kFloat64);
  const auto x0 = torch::cat({x0_params, StateJointsCm(body, torch::cat({x0_params, pad}, 1), {})}, 1);
  auto gen = at::make_generator<at::CPUGeneratorImpl>(11);
  torch::Tensor truth;
  {
    torch::NoGradGuard no_grad;
    const PriorRollout roll = model->dvae()->SamplePrior(x0, 6, gen);
    truth = StateJointsCm(body, torch::cat({x0.unsqueeze(1), roll.decoded.mu_x}, 1), {});  // [1,7,66] cm
  }
  const double sigma = 0.5;  // cm per coordinate
  DenoiserBatch batch = w.batch;
  torch::manual_seed(5);
  batch.y = truth + sigma * torch::randn_like(truth);
  batch.mask = torch::ones_like(truth);
  // The "IK state" of the noisy first frame: the true parameters with a small error.
  batch.states = w.batch.states.clone();
  batch.states.select(1, 0).narrow(1, 0, 135).add_(0.5 * torch::randn({1, 135}, torch::kFloat64));

  LatentFitOptions options;
  options.warm_start = LatentWarmStart::kPrior;
  options.solver.max_num_iterations = 300;
  options.solver.function_tolerance = 1e-10;
  options.log = false;
  torch::Tensor wx0, wz;
  WarmStartLatents(model, body, batch, LatentWarmStart::kPrior, &wx0, &wz);
  const LatentFitProblem problem(model->dvae(), body, batch, LatentNoiseModel{2.0, 1.0});
  const std::vector<double> warm = problem.Pack(wx0, wz);
  const double warm_error = RmsCm(problem.Decode(warm.data()).joints, truth);

  const LatentFitResult fit = FitClipLatents(model, body, batch, options);
  const double fit_error = RmsCm(fit.decoded.joints, truth);
  const double noise_error = RmsCm(batch.y, truth);
  RecordProperty("warm_error_cm", std::to_string(warm_error));
  RecordProperty("noise_error_cm", std::to_string(noise_error));
  RecordProperty("fit_error_cm", std::to_string(fit_error));
  EXPECT_LT(fit.summary.final_cost, fit.summary.initial_cost);
  EXPECT_LT(fit_error, noise_error) << "warm " << warm_error << " noise " << noise_error;
  EXPECT_LT(fit_error, sigma);
  EXPECT_LT(fit_error, warm_error);
  EXPECT_GT(fit.summary.iterations(), 0);
  EXPECT_EQ(fit.summary.solver.termination_type, ceres::CONVERGENCE);
  EXPECT_EQ(fit.summary.parameters, 135 + 6 * 4);

  // The same short solve without the eigenvalue scaling of the initial inverse Hessian takes
  // other steps: the option reaches Ceres. (Which gets further depends on the problem; on
  // the shipped model's 1-s clips the scaled start reaches 95% of 100 iterations' cost drop
  // in 30, the identity 87%: docs/denoising.md.)
  options.solver.max_num_iterations = 8;
  const double scaled = FitClipLatents(model, body, batch, options).summary.final_cost;
  options.solver.use_approximate_eigenvalue_bfgs_scaling = false;
  const double unscaled = FitClipLatents(model, body, batch, options).summary.final_cost;
  EXPECT_NE(scaled, unscaled);
}

TEST(LatentFitOptionsTest, BadSettingsGiveOneLineErrors) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Ceres checks its own options, by name; the fit refuses them before any work.
  MotionDenoiser model = DoubleDenoiser();
  const ClipWindows w = DoubleWindows(10, 3);
  LatentFitOptions o;
  o.solver.max_num_iterations = -2;
  const std::string iterations = message([&] { FitClipLatents(model, DoubleBody(), w.batch, o); });
  EXPECT_EQ(iterations.rfind("latent fit options: ", 0), 0u) << iterations;
  EXPECT_NE(iterations.find("max_num_iterations"), std::string::npos) << iterations;
  o = LatentFitOptions();
  o.solver.max_solver_time_in_seconds = -1;
  EXPECT_NE(message([&] { o.Validate("opts"); }).find("max_solver_time_in_seconds"), std::string::npos);
  // Dense BFGS on a long clip would allocate n^2 doubles: refused with a hint.
  const DenoiserBatch many = ConcatBatches(std::vector<DenoiserBatch>(30, w.batch));  // 60 windows
  o = LatentFitOptions();
  o.solver.line_search_direction_type = ceres::BFGS;
  EXPECT_EQ(message([&] { FitClipLatents(model, DoubleBody(), many, o); }),
            "latent fit: bfgs keeps a dense inverse Hessian: 9540 parameters (60 windows) exceed its limit "
            "of 8192; use lbfgs");
}

}  // namespace
}  // namespace mdvae
