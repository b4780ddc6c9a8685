// Optimisation mode's machinery (Denoise with DenoiseMode::kOptimize, denoise/denoise.h;
// docs/denoising.md "Optimisation mode"): per clip, the initial states x0 and latents z_{1:T}
// of all its windows are fitted together by Ceres's GradientProblemSolver on
// LatentFitProblem (denoise/latent_fit_problem.h), warm started from the regression pass
// (default) or from the prior alone; the result is assembled exactly like regression mode's
// (same windows, fusion and cross-fades).
#pragma once

#include <torch/torch.h>

#include "denoise/denoise_options.h"
#include "denoise/denoise_result.h"
#include "denoise/denoise_summary.h"
#include "config/inference_options.h"
#include "denoise/latent_fit_problem.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation_clip.h"

namespace mdvae {

class BodyModel;

struct LatentFitResult {
  LatentFitDecoded decoded;  // fitted windows
  LatentFitSummary summary;
};

// The warm start of `batch` (windows of one clip): x0 [W,D], z [W,T,Z] in the model's dtype.
void WarmStartLatents(const MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                      LatentWarmStart warm_start, torch::Tensor* x0, torch::Tensor* z);

// Fits all windows of `batch` in one solve. The noise model is the denoiser's noise prior.
LatentFitResult FitClipLatents(const MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                               const LatentFitOptions& options);

// A prepared 30 Hz clip: its windows (options.stride) fitted, then assembled with `inference`.
DenoiseResult OptimizeDenoiseClip(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                                  const DenoiseOptions& options, const InferenceOptions& inference,
                                  LatentFitSummary* summary);

}  // namespace mdvae
