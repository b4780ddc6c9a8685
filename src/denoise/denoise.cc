#include "denoise/denoise.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/worker_threads.h"
#include "config/inference_options.h"
#include "denoise/clip_segments.h"
#include "denoise/internal/clip_finetune.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/export_fit.h"
#include "denoise/latent_fit.h"
#include "denoise/internal/regression_denoise.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "smpl/body_model.h"

namespace mdvae {

static_assert(kInferenceFramesPerSecond == kDefaultTargetFps, "the inference settings' speeds assume the pipeline's rate");
namespace {

// The call's inference settings: the options' own, else the model's (denoiser.json).
InferenceOptions InferenceOf(const MotionDenoiser& model, const DenoiseOptions& options) {
  return options.inference.value_or(InferenceOptionsOf(model->config()));
}

DenoiseSummary ModeSummary(DenoiseMode mode) {
  DenoiseSummary s;
  s.mode = mode;
  return s;
}

// One prepared clip in a mode that solves clips one by one (optimize, finetune-clip).
DenoiseResult DenoiseOneClip(const MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                             const DenoiseOptions& options, const InferenceOptions& inference,
                             DenoiseSummary* summary) {
  DenoiseSummary s = ModeSummary(options.mode);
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

// Observations, each denoised whole (validated by the caller).
std::vector<DenoiseResult> DenoiseWholeObservations(const MotionDenoiser& model, const BodyModel& body,
                                                    const std::vector<Observation>& observations,
                                                    const std::vector<std::string>& where,
                                                    const DenoiseOptions& options,
                                                    std::vector<DenoiseSummary>* summaries) {
  const InferenceOptions inference = InferenceOf(model, options);
  summaries->assign(observations.size(), ModeSummary(options.mode));
  std::vector<DenoiseResult> results;
  if (options.mode == DenoiseMode::kRegression) {
    results = RegressionDenoiseObservations(model, body, observations, where, options, inference);
  } else {
    for (size_t k = 0; k < observations.size(); ++k) {
      const ObservationClip clip =
          ClipFromObservation(observations[k], body, where[k], options.ik, inference.canonical_sigma_frames);
      results.push_back(FinishObservationResult(DenoiseOneClip(model, body, clip, options, inference, &(*summaries)[k]),
                                                observations[k], where[k]));
    }
  }
  ExportAll(body, options, &results, summaries);
  return results;
}

// The segments of an observation under the options (one: denoised whole).
std::vector<ClipSegment> SegmentsOf(int64_t n, double fps, const DenoiseOptions& options) {
  return PlanDenoiseSegments(n, fps, options.segment_seconds, options.segment_margin_seconds, options.stride);
}

}  // namespace

// Each segment read, denoised, its core kept and exported (continuing the pieces before it)
// and handed over before the next is read. The shape is the observation's own betas, or
// fitted once to the first segment's frames (enough frames at the default 300 s, and a fit
// of the whole clip would read all of it) and kept for every segment.
void DenoiseInPieces(const MotionDenoiser& model, const BodyModel& body, const ObservationSource& source,
                     const DenoiseOptions& options, const std::function<void(DenoiseResult&& piece)>& sink,
                     DenoiseSummary* summary) {
  options.Validate("denoise options");
  const std::string& where = source.where();
  CheckModelMatchesBody(model, body, where);
  const std::vector<ClipSegment> segments = SegmentsOf(source.num_frames(), source.fps(), options);
  if (segments.size() == 1) {
    std::vector<DenoiseSummary> s;
    DenoiseResult r = std::move(
        DenoiseWholeObservations(model, body, {source.Frames(0, source.num_frames())}, {where}, options, &s)[0]);
    if (summary) *summary = std::move(s[0]);
    sink(std::move(r));
    return;
  }
  DenoiseOptions segment_options = options;
  segment_options.export_fit.enabled = false;
  DenoiseSummary total = ModeSummary(options.mode);
  ExportContinuation continuation;
  torch::Tensor betas;
  for (const ClipSegment& s : segments) {
    std::vector<DenoiseSummary> part;
    DenoiseResult core = [&] {
      Observation segment = source.Frames(s.begin, s.end);
      if (!betas.defined()) betas = ClipBetas(PrepareObservation(segment, where), body);
      segment.betas = betas;
      const DenoiseResult r =
          std::move(DenoiseWholeObservations(model, body, {segment}, {where}, segment_options, &part)[0]);
      return SliceDenoiseResult(r, s.core_begin - s.begin, s.core_end - s.begin);
    }();
    BodyJointFitSummary fit;
    ExportDenoiseResult(body, options.export_fit, &core, &fit, &continuation);
    total.export_fit.Add(fit);
    total.segments.push_back(std::move(part[0]));
    sink(std::move(core));
  }
  if (summary) *summary = std::move(total);
}

void DenoiseInPieces(const MotionDenoiser& model, const BodyModel& body, const Observation& observation,
                     const std::string& where, const DenoiseOptions& options,
                     const std::function<void(DenoiseResult&& piece)>& sink, DenoiseSummary* summary) {
  DenoiseInPieces(model, body, ObservationSource(observation, where), options, sink, summary);
}

int64_t SegmentCount(const ObservationSource& source, const DenoiseOptions& options) {
  return static_cast<int64_t>(SegmentsOf(source.num_frames(), source.fps(), options).size());
}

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
  if (summaries) summaries->assign(clips.size(), ModeSummary(options.mode));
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
  // Clips longer than a segment go one by one, in segments; the others together, as they are.
  std::vector<std::vector<ClipSegment>> segments(observations.size());
  std::vector<size_t> whole, segmented;
  for (size_t k = 0; k < observations.size(); ++k) {
    segments[k] = SegmentsOf(observations[k].num_frames(), observations[k].fps, options);
    (segments[k].size() > 1 ? segmented : whole).push_back(k);
  }
  std::vector<DenoiseResult> results(observations.size());
  if (summaries) summaries->assign(observations.size(), ModeSummary(options.mode));
  if (!whole.empty()) {
    std::vector<Observation> obs;
    std::vector<std::string> names;
    for (size_t k : whole) {
      obs.push_back(observations[k]);
      names.push_back(where[k]);
    }
    std::vector<DenoiseSummary> s;
    std::vector<DenoiseResult> r = DenoiseWholeObservations(model, body, obs, names, options, &s);
    for (size_t i = 0; i < whole.size(); ++i) {
      results[whole[i]] = std::move(r[i]);
      if (summaries) (*summaries)[whole[i]] = std::move(s[i]);
    }
  }
  for (size_t k : segmented) {
    std::vector<DenoiseResult> pieces;
    DenoiseInPieces(model, body, observations[k], where[k], options,
                    [&](DenoiseResult&& piece) { pieces.push_back(std::move(piece)); },
                    summaries ? &(*summaries)[k] : nullptr);
    results[k] = ConcatDenoiseResults(pieces);
  }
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
