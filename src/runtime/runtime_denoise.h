// Regression-mode denoising without LibTorch, end to end: what Denoise (denoise/denoise.h)
// does with DenoiseMode::kRegression for joint observations, on plain arrays, from a model
// folder loaded by LoadRuntimeModel and a body read by ReadBodyArrays. The stages are the
// LibTorch path's own where it has plain-buffer forms (the preparation, the IK, M_beta, the
// fusion, the assembly, the export fit); tests/runtime/runtime_equivalence_test.cc holds every
// output to the LibTorch path's to 1e-5.
//
//   const RuntimeModel model = LoadRuntimeModel("data/models/default");
//   const BodyArrays body = ReadBodyArrays("data/body/neutral.npz");
//   const ResultArrays r = RuntimeDenoise(model, body, ReadObservationArrays(path), path, {});
//   WriteResultArrays(out, r);
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "bodyfit/body_joint_fit.h"
#include "config/inference_options.h"
#include "runtime/body_arrays.h"
#include "runtime/export_fit_options.h"
#include "runtime/observation_arrays.h"
#include "runtime/observation_rows.h"
#include "runtime/result_arrays.h"
#include "runtime/runtime_model.h"

namespace mdvae {

// DenoiseOptions' fields that regression reads (denoise/denoise_options.h has why each).
struct RuntimeDenoiseOptions {
  int64_t stride = 15;
  std::optional<InferenceOptions> inference;  // unset: the model's (denoiser.json)
  int64_t batch_size = 64;
  int network_threads = 1;
  ExportFitOptions export_fit;
  // Observations longer than this are denoised in segments with segment_margin_seconds of
  // context each side (RuntimeDenoiseInPieces; DenoiseOptions has why). 0: every clip whole.
  double segment_seconds = 300.0;
  double segment_margin_seconds = 4.0;  // > what a kept frame reads (~2.2 s: docs/denoising.md "Long clips")

  // DenoiseOptions::Validate's checks and messages.
  void Validate(const std::string& where) const;
};

// Many observations (where[k] names observations[k]); windows of one length share forward
// passes of up to options.batch_size windows. Results at each input's rate and frame count,
// with its mask, exported (runtime/result_export.h). `fits` (may be null) gets each export
// fit's summary. Throws "<where>: ..." for unusable input.
std::vector<ResultArrays> RuntimeDenoise(const RuntimeModel& model, const BodyArrays& body,
                                         const std::vector<ObservationArrays>& observations,
                                         const std::vector<std::string>& where, const RuntimeDenoiseOptions& options,
                                         std::vector<BodyJointFitSummary>* fits = nullptr);
ResultArrays RuntimeDenoise(const RuntimeModel& model, const BodyArrays& body, const ObservationArrays& observation,
                            const std::string& where, const RuntimeDenoiseOptions& options,
                            BodyJointFitSummary* fit = nullptr);

// DenoiseInPieces (denoise/denoise.h) on arrays: an observation longer than
// options.segment_seconds read a segment at a time, each denoised, its core kept and exported
// (continuing the pieces before it, runtime/result_export.h) and handed to `sink` before the
// next is read; one piece, the whole clip, when it is not longer. The shape is the
// observation's own betas, or fitted once to the first segment's frames and kept for every
// segment. `fit` (may be null) gets the export fits' summary over the pieces.
void RuntimeDenoiseInPieces(const RuntimeModel& model, const BodyArrays& body, const ObservationRows& source,
                            const RuntimeDenoiseOptions& options, const std::function<void(ResultArrays&& piece)>& sink,
                            BodyJointFitSummary* fit = nullptr);
// How many segments RuntimeDenoiseInPieces splits the observation into (1: whole).
int64_t RuntimeSegmentCount(const ObservationRows& source, const RuntimeDenoiseOptions& options);

// CheckModelMatchesBody's checks: "<where>: model state_dim D does not match ..." and
// "<where>: body model has J joints, the denoiser needs >= 22".
void CheckRuntimeModelMatchesBody(const RuntimeModel& model, const BodyArrays& body, const std::string& where);

}  // namespace mdvae
