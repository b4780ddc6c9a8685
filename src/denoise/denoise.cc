#include "denoise/denoise.h"

#include <algorithm>

#include "common/error.h"
#include "common/worker_threads.h"
#include "denoise/internal/clip_finetune.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/export_fit.h"
#include "denoise/latent_fit.h"
#include "denoise/internal/regression_denoise.h"
#include "motion/motion_state.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// The call's inference settings: the options' own, else the model's (denoiser.json).
InferenceOptions InferenceOf(const MotionDenoiser& model, const DenoiseOptions& options) {
  return options.inference.value_or(InferenceOptionsOf(model->config()));
}

// One prepared clip in a mode that solves clips one by one (optimize, finetune-clip).
DenoiseResult DenoiseOneClip(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                             const DenoiseOptions& options, const InferenceOptions& inference,
                             DenoiseSummary* summary) {
  DenoiseSummary s;
  s.mode = options.mode;
  DenoiseResult r;
  switch (options.mode) {
    case DenoiseMode::kRegression:
      r = std::move(RegressionDenoiseClips(model, body, {clip}, options, inference)[0]);
      break;
    case DenoiseMode::kOptimize:
      r = OptimizeDenoiseClip(model, body, clip, options, inference, &s.latent_fit);
      break;
    case DenoiseMode::kFinetuneClip:
      r = FinetuneClipDenoiseClip(model, body, clip, options, inference, &s.finetune_clip);
      break;
  }
  if (summary) *summary = s;
  return r;
}

// The parameters every export writes, fitted to the result's joints (denoise/export_fit.h).
void Export(const BodyModel& body, const DenoiseOptions& options, DenoiseResult* r, DenoiseSummary* summary) {
  ExportDenoiseResult(body, options.export_fit, r, summary ? &summary->export_fit : nullptr);
}

// Results are independent: split over options.workers threads (every k-th result to one), as
// regression's pipelines are.
void ExportAll(const BodyModel& body, const DenoiseOptions& options, std::vector<DenoiseResult>* results,
               std::vector<DenoiseSummary>* summaries) {
  const int64_t count = static_cast<int64_t>(results->size());
  const int64_t workers = std::max<int64_t>(1, std::min(options.workers, count));
  RunWorkers(workers, [&](int64_t worker) {
    for (int64_t k = worker; k < count; k += workers) {
      Export(body, options, &(*results)[k], summaries ? &(*summaries)[k] : nullptr);
    }
  });
}

}  // namespace

void CheckModelMatchesBody(const MotionDenoiser& model, const BodyModel& body, const std::string& where) {
  const int64_t d = model->dvae()->config().state_dim;
  if (d != StateLayout::kDim) {
    throw MakeError(where, "model state_dim ", d, " does not match the body state size ", StateLayout::kDim);
  }
  if (body.num_joints() < 22) {
    throw MakeError(where, "body model has ", body.num_joints(), " joints, the denoiser needs >= 22");
  }
}

std::vector<DenoiseResult> Denoise(const MotionDenoiser& model, const BodyModel& body,
                                   const std::vector<ObservationClip>& clips, const DenoiseOptions& options,
                                   std::vector<DenoiseSummary>* summaries) {
  options.Validate("denoise options");
  for (const auto& clip : clips) CheckModelMatchesBody(model, body, clip.name);
  const InferenceOptions inference = InferenceOf(model, options);
  if (summaries) summaries->assign(clips.size(), DenoiseSummary{options.mode, {}, {}, {}});
  std::vector<DenoiseResult> results;
  if (options.mode == DenoiseMode::kRegression) {
    results = RegressionDenoiseClips(model, body, clips, options, inference);
  } else {
    for (size_t c = 0; c < clips.size(); ++c) {
      results.push_back(
          DenoiseOneClip(model, body, clips[c], options, inference, summaries ? &(*summaries)[c] : nullptr));
    }
  }
  ExportAll(body, options, &results, summaries);
  return results;
}

DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                      const DenoiseOptions& options, DenoiseSummary* summary) {
  options.Validate("denoise options");
  CheckModelMatchesBody(model, body, clip.name);
  DenoiseResult r = DenoiseOneClip(model, body, clip, options, InferenceOf(model, options), summary);
  Export(body, options, &r, summary);
  return r;
}

std::vector<DenoiseResult> Denoise(const MotionDenoiser& model, const BodyModel& body,
                                   const std::vector<Observation>& observations,
                                   const std::vector<std::string>& where, const DenoiseOptions& options,
                                   std::vector<DenoiseSummary>* summaries) {
  if (where.size() != observations.size()) {
    throw MakeError("denoise", observations.size(), " observations but ", where.size(), " names");
  }
  options.Validate("denoise options");
  for (size_t k = 0; k < observations.size(); ++k) ValidateObservation(observations[k], where[k]);
  for (const auto& w : where) CheckModelMatchesBody(model, body, w);
  const InferenceOptions inference = InferenceOf(model, options);
  std::vector<DenoiseResult> results;
  if (options.mode == DenoiseMode::kRegression) {
    if (summaries) summaries->assign(observations.size(), DenoiseSummary{options.mode, {}, {}, {}});
    results = RegressionDenoiseObservations(model, body, observations, where, options, inference);
  } else {
    if (summaries) summaries->assign(observations.size(), DenoiseSummary{});
    for (size_t k = 0; k < observations.size(); ++k) {
      const ObservationClip clip =
          ClipFromObservation(observations[k], body, where[k], options.ik, inference.canonical_sigma_frames);
      DenoiseSummary* s = summaries ? &(*summaries)[k] : nullptr;
      results.push_back(FinishObservationResult(DenoiseOneClip(model, body, clip, options, inference, s),
                                                observations[k], where[k]));
    }
  }
  ExportAll(body, options, &results, summaries);
  return results;
}

DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const Observation& observation,
                      const std::string& where, const DenoiseOptions& options, DenoiseSummary* summary) {
  std::vector<DenoiseSummary> summaries;
  DenoiseResult r = std::move(Denoise(model, body, std::vector<Observation>{observation},
                                      std::vector<std::string>{where}, options, &summaries)[0]);
  if (summary) *summary = summaries[0];
  return r;
}

DenoiseResult Denoise(const MotionDenoiser& model, const BodyModel& body, const MotionSequence& sequence,
                      const std::string& where, const DenoiseOptions& options, DenoiseSummary* summary) {
  options.Validate("denoise options");
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromSequence(sequence, body, where);
  DenoiseResult r = FinishSequenceResult(
      DenoiseOneClip(model, body, clip, options, InferenceOf(model, options), summary), sequence);
  Export(body, options, &r, summary);
  return r;
}

}  // namespace mdvae
