// What Denoise reports about one clip, per mode (as Ceres's Solver::Summary): the regression
// pass reports nothing beyond its result; the optimisation mode holds Ceres's own summary of
// the solve; finetune-clip the losses before and after tuning.
#pragma once

#include <ceres/gradient_problem_solver.h>

#include <cstdint>
#include <string>
#include <vector>

#include "denoise/denoise_options.h"
#include "denoise/latent_fit_problem.h"
#include "bodyfit/body_joint_fit.h"

namespace mdvae {

struct LatentFitSummary {
  LatentWarmStart warm_start = LatentWarmStart::kRegression;
  int64_t windows = 0, parameters = 0;
  // The objective's terms (LatentFitTerms, denoise/latent_fit_problem.h) at the warm start and at the result
  // (the warm start again when Ceres's solution is unusable); costs are their totals.
  LatentFitTerms initial_terms, final_terms;
  double initial_cost = 0, final_cost = 0;
  double warm_start_seconds = 0;
  ceres::GradientProblemSolver::Summary solver;  // the solve, as Ceres reports it

  int iterations() const;  // Ceres iterations, excluding its iteration 0
  std::string OneLine() const;  // for logs
  std::string ToJson() const;   // the OUT.summary.json file
};

struct ClipFinetuneSummary {
  int iterations = 0;
  int64_t windows = 0;
  double initial_loss = 0, final_loss = 0;  // negative ELBO per window, posterior-mean pass
  double seconds = 0;

  std::string OneLine() const;
  std::string ToJson() const;
};

struct DenoiseSummary {
  DenoiseMode mode = DenoiseMode::kRegression;
  LatentFitSummary latent_fit;        // kOptimize
  ClipFinetuneSummary finetune_clip;  // kFinetuneClip
  BodyJointFitSummary export_fit;     // every mode: the fit of the written parameters (frames 0: off)
  // A clip denoised in segments (DenoiseOptions::segment_seconds): one summary per segment, in
  // order (their export_fit empty), latent_fit and finetune_clip above left empty, and
  // export_fit that of the one fit over the joined clip.
  std::vector<DenoiseSummary> segments;

  // The mode's line and JSON; regression has no summary line (empty) and {"mode": "regression"}.
  // In segments: "segment k/K: " + each segment's line, joined by newlines, and
  // {"mode": ..., "segments": [each segment's JSON]}.
  std::string OneLine() const;
  std::string ToJson() const;
};

}  // namespace mdvae
