// Denoising, one entry point (as Ceres's one Solve): Denoise(model, body, input, options,
// &summary) with the mode in the options (denoise/denoise_options.h):
//   kRegression    one forward pass of the fine-tuned denoiser per window (seed Sec. 4);
//   kOptimize      per clip, Ceres fits the windows' x0 and z under the learned prior, warm
//                  started from regression (denoise/latent_fit.h);
//   kFinetuneClip  a copy of the denoiser fine-tuned on the clip, then regression
//                  (denoise/internal/clip_finetune.h; the seed's own optimisation mode).
// Every mode assembles its result the same way (windows cross-faded onto the clip, the
// estimate fused with the observation by variance, brought back to the input's frame rate).
// The model is only read: no weight, setting or train/eval mode of it changes (no layer of
// it behaves differently in training mode, so either mode gives the same result).
//
//   DenoiseOptions options;
//   options.mode = DenoiseMode::kOptimize;
//   DenoiseSummary summary;
//   const DenoiseResult r = Denoise(model, body, ReadObservation(path), path, options, &summary);
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "denoise/denoise_options.h"
#include "denoise/denoise_result.h"
#include "denoise/denoise_summary.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "denoise/observation_source.h"
#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

// A prepared 30 Hz clip (ClipFromObservation / ClipFromSequence); the result at 30 Hz.
DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                      const DenoiseOptions& options, DenoiseSummary* summary = nullptr);
// Many clips; in regression mode their windows share forward passes of up to
// options.batch_size windows (what makes it fast on many short clips), the other modes solve
// them one by one. `summaries` (may be null) gets one per clip.
std::vector<DenoiseResult> Denoise(const MotionDenoiser& model, const BodyModel& body,
                                   const std::vector<ObservationClip>& clips, const DenoiseOptions& options,
                                   std::vector<DenoiseSummary>* summaries = nullptr);

// Joint observations (the .npz schema of denoise/observation.h) at any frame rate; the result
// at the input's rate and frame count, with its mask. `where` names the input in errors:
// "<where>: ..." for unusable input (ValidateObservation's checks first, as for a file).
DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const Observation& observation,
                      const std::string& where, const DenoiseOptions& options, DenoiseSummary* summary = nullptr);
// Many observations (where[k] names observations[k]); in regression mode batched as the clips
// above and split over options.workers pipelines.
std::vector<DenoiseResult> Denoise(const MotionDenoiser& model, const BodyModel& body,
                                   const std::vector<Observation>& observations,
                                   const std::vector<std::string>& where, const DenoiseOptions& options,
                                   std::vector<DenoiseSummary>* summaries = nullptr);

// One joint observation in its segments (DenoiseOptions::segment_seconds,
// denoise/clip_segments.h; a clip of one segment is one piece), read a segment at a time
// (denoise/observation_source.h): each segment's kept frames are exported and handed to `sink`
// in order, then freed, so memory holds one segment's frames, working set and results
// whatever the clip's length, and a writer can write the file as the pieces come
// (denoise/denoise_result_writer.h). The body shape is the observation's betas, or fitted to
// the first segment's frames and kept; the export's betas come from the first piece's fused
// joints, and each piece's export fit starts from the frame before it (runtime/result_export.h,
// ExportContinuation). Denoise above joins these same pieces for a clip longer than a
// segment. `summary` (may be null) lists the segments'.
void DenoiseInPieces(const MotionDenoiser& model, const BodyModel& body, const ObservationSource& source,
                     const DenoiseOptions& options, const std::function<void(DenoiseResult&& piece)>& sink,
                     DenoiseSummary* summary = nullptr);
void DenoiseInPieces(const MotionDenoiser& model, const BodyModel& body, const Observation& observation,
                     const std::string& where, const DenoiseOptions& options,
                     const std::function<void(DenoiseResult&& piece)>& sink, DenoiseSummary* summary = nullptr);
// How many segments Denoise and DenoiseInPieces split the observation into (1: whole).
int64_t SegmentCount(const ObservationSource& source, const DenoiseOptions& options);

// SMPL-parameter observations (AMASS .npz); hands and gender are passed through from the input.
DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const MotionSequence& sequence,
                      const std::string& where, const DenoiseOptions& options, DenoiseSummary* summary = nullptr);

// Throws "<where>: ..." when the model and the body disagree (state size, joint count).
void CheckModelMatchesBody(const MotionDenoiser& model, const BodyModel& body, const std::string& where);

}  // namespace mdvae
