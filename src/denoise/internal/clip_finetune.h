// finetune-clip's machinery (Denoise with DenoiseMode::kFinetuneClip, denoise/denoise.h), the
// seed's own optimisation mode (Sec. 5.2: a fixed number of iterations per clip, 50 on AMASS,
// 200 on i3DB): a COPY of the denoiser has its encoder, initial-state and noise predictors
// fine-tuned on the windows of the clip itself (Adamax on the negative ELBO of
// denoise/internal/elbo_terms.h, decoder and prior frozen, full KL weight), then regression mode runs
// with the tuned copy. The given model is untouched, so every clip starts from the same weights.
#pragma once

#include "denoise/denoise_options.h"
#include "denoise/denoise_result.h"
#include "denoise/denoise_summary.h"
#include "config/inference_options.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation_clip.h"

namespace mdvae {

class BodyModel;

// A new denoiser with the same configs and a copy of every parameter and buffer.
MotionDenoiser CloneDenoiser(const MotionDenoiser& model);

// Fine-tunes `model` in place on `batch` (the windows of one clip); leaves it in eval mode.
ClipFinetuneSummary FinetuneOnClip(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                                   const ClipFinetuneOptions& options);

// Clone, FinetuneOnClip on the clip's windows (options.stride), regression with the copy (30 Hz).
DenoiseResult FinetuneClipDenoiseClip(const MotionDenoiser& model, const BodyModel& body,
                                      const ObservationClip& clip, const DenoiseOptions& options,
                                      const InferenceOptions& inference, ClipFinetuneSummary* summary);

}  // namespace mdvae
