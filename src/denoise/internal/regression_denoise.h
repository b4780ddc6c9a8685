// Regression mode's machinery (Denoise with DenoiseMode::kRegression, denoise/denoise.h):
// one forward pass of the fine-tuned denoiser per window (posterior means of x0 and z),
// windows cross-faded onto the clip (motion/windows.h StitchWindows), the final estimate
// fused with the observation by variance (per frame, denoise/variance_fusion.h, or over time,
// denoise/temporal_fusion.h, as the inference settings say) and brought back to the input's
// frame rate. finetune-clip runs it too, with its tuned copy.
#pragma once

#include <string>
#include <vector>

#include "denoise/denoise_options.h"
#include "denoise/denoise_result.h"
#include "config/inference_options.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"

namespace mdvae {

class BodyModel;

// Prepared 30 Hz clips, their windows sharing forward passes of up to options.batch_size
// windows; results at 30 Hz. Uses options.stride, batch_size and network_threads.
std::vector<DenoiseResult> RegressionDenoiseClips(const MotionDenoiser& model, const BodyModel& body,
                                                  const std::vector<ObservationClip>& clips,
                                                  const DenoiseOptions& options, const InferenceOptions& inference);

// Observations (where[k] names observations[k] in errors) prepared side by side, batched as
// RegressionDenoiseClips, split over options.workers pipelines; results at each input's rate.
std::vector<DenoiseResult> RegressionDenoiseObservations(const MotionDenoiser& model, const BodyModel& body,
                                                         const std::vector<Observation>& observations,
                                                         const std::vector<std::string>& where,
                                                         const DenoiseOptions& options,
                                                         const InferenceOptions& inference);

}  // namespace mdvae
