// Optimisation mode (`mdvae denoise --mode optimize`, docs/denoising.md "Optimisation
// mode"): per clip, the initial states x0 and latents z_{1:T} of all its windows are fitted
// together by Ceres's GradientProblemSolver (L-BFGS by default) on LatentFitProblem, warm
// started from the regression pass (default) or from the prior alone; the result is
// assembled exactly like regression mode's (same windows, fusion and cross-fades).
#pragma once

#include <ceres/types.h>
#include <torch/torch.h>

#include <string>

#include "denoise/joint_ik.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "denoise/regression_denoise.h"
#include "fitting/latent_fit_problem.h"

namespace mdvae {

class BodyModel;

enum class LatentWarmStart {
  kRegression,  // the denoiser's posterior means of x0 (mu_omega) and z (mu_q)
  kPrior,       // x0 = the observation's IK state, z = the prior's means rolled out from it
};

struct LatentFitOptions {
  int max_iterations = 100;
  double time_budget_s = 0;         // per clip, the solver's wall clock; 0 = none
  std::string line_search = "lbfgs";  // lbfgs | bfgs (dense: <= 8192 parameters) | steepest
  int lbfgs_memory = 20;
  // Ceres's use_approximate_eigenvalue_bfgs_scaling: start each (L-)BFGS step from
  // gamma I, gamma = s'y / y'y (Nocedal & Wright 7.20, as PyTorch's LBFGS), not from I.
  bool eigenvalue_scaling = true;
  LatentWarmStart warm_start = LatentWarmStart::kRegression;
  double function_tolerance = 1e-7;   // Ceres's relative cost change for convergence
  int64_t stride = 15;                // window stride, as regression mode's --denoise_stride
  JointIkOptions ik;
  bool log = true;                    // LOG(INFO) the summary line

  // Throws "<where>: ..." (one line) for an unusable setting.
  void Validate(const std::string& where) const;
};

// "regression" / "prior"; throws "<where>: ..." otherwise.
LatentWarmStart ParseLatentWarmStart(const std::string& name, const std::string& where);
std::string LatentWarmStartName(LatentWarmStart w);
// "lbfgs" / "bfgs" / "steepest"; throws "<where>: ..." otherwise.
ceres::LineSearchDirectionType ParseLineSearchDirection(const std::string& name, const std::string& where);

struct LatentFitSummary {
  std::string warm_start, line_search;
  int64_t windows = 0, parameters = 0;
  int iterations = 0;               // Ceres iterations (excluding its iteration 0)
  int cost_evaluations = 0, gradient_evaluations = 0;
  double initial_cost = 0, final_cost = 0;
  LatentFitTerms initial_terms, final_terms;
  std::string termination;          // CONVERGENCE / NO_CONVERGENCE / FAILURE / USER_SUCCESS ...
  std::string message;              // Ceres's reason
  double warm_start_seconds = 0, solve_seconds = 0;

  std::string OneLine() const;      // for logs
  std::string ToJson() const;       // the OUT.summary.json file
};

struct LatentFitResult {
  LatentFitDecoded decoded;         // fitted windows
  LatentFitSummary summary;
};

// The warm start of `batch` (windows of one clip): x0 [W,D], z [W,T,Z] in the model's dtype.
void WarmStartLatents(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                      LatentWarmStart warm_start, torch::Tensor* x0, torch::Tensor* z);

// Fits all windows of `batch` in one solve. The noise model is the denoiser's noise prior.
LatentFitResult FitClipLatents(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                               const LatentFitOptions& options);

// Optimisation-mode counterparts of DenoiseClip / RegressionDenoise / RegressionDenoiseSequence:
// same inputs, same result format; `summary` (may be null) receives the solve's summary.
DenoiseResult OptimizeDenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                                  const LatentFitOptions& options, LatentFitSummary* summary = nullptr);
DenoiseResult OptimizeDenoise(MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                              const std::string& where, const LatentFitOptions& options,
                              LatentFitSummary* summary = nullptr);
DenoiseResult OptimizeDenoiseSequence(MotionDenoiser& model, const BodyModel& body, const MotionSequence& seq,
                                      const std::string& where, const LatentFitOptions& options,
                                      LatentFitSummary* summary = nullptr);

}  // namespace mdvae
