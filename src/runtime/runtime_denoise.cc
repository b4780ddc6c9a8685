#include "runtime/runtime_denoise.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/error.h"
#include "kernels/resample_grid.h"
#include "kernels/rotation_kernels.h"
#include "kernels/state_layout.h"
#include "runtime/clip_arrays.h"
#include "runtime/result_assembly.h"
#include "runtime/result_export.h"
#include "runtime/segment_plan.h"
#include "runtime/window_estimates.h"

namespace mdvae {
namespace {

constexpr double kRuntimeFps = 30.0;
constexpr int64_t kRuntimeJoints = 22;

// The rows [first, first + count) of every window array, in passes the caller concatenated.
WindowArrays ConcatWindows(const std::vector<const WindowArrays*>& parts) {
  if (parts.size() == 1) return *parts[0];
  WindowArrays all;
  all.length = parts[0]->length;
  all.betas = 0;
  for (const WindowArrays* p : parts) all.betas = std::max(all.betas, p->betas);
  for (const WindowArrays* p : parts) {
    all.count += p->count;
    all.starts.insert(all.starts.end(), p->starts.begin(), p->starts.end());
    all.transforms.insert(all.transforms.end(), p->transforms.begin(), p->transforms.end());
    all.states.insert(all.states.end(), p->states.begin(), p->states.end());
    all.y.insert(all.y.end(), p->y.begin(), p->y.end());
    all.mask.insert(all.mask.end(), p->mask.begin(), p->mask.end());
    // Rows of fewer betas padded with zeros (they add nothing), as ConcatBatches pads.
    for (int64_t k = 0; k < p->count; ++k) {
      for (int64_t b = 0; b < all.betas; ++b) {
        all.window_betas.push_back(b < p->betas ? p->window_betas[k * p->betas + b] : 0.0f);
      }
    }
  }
  return all;
}

// Rows [first, first + count) of the estimates of many clips' windows.
WindowEstimateArrays Slice(const WindowEstimateArrays& e, int64_t first, int64_t count) {
  constexpr int64_t D = StateLayout::kDim, C = 66, J = 22;
  const int64_t L = e.length;
  WindowEstimateArrays s;
  s.count = count;
  s.length = L;
  const auto rows = [&](const std::vector<float>& v, int64_t width) {
    return v.empty() ? std::vector<float>{}
                     : std::vector<float>(v.begin() + first * L * width, v.begin() + (first + count) * L * width);
  };
  s.states = rows(e.states, D);
  s.decoded = rows(e.decoded, C);
  s.fused = rows(e.fused, C);
  s.variance = rows(e.variance, J);
  return s;
}

// ToInputRate (denoise/denoise_result_assembly.h): 30 Hz -> fps with n frames, the states
// blended linearly and the rotations re-projected by Gram-Schmidt. The identity at 30 Hz.
void ToInputRateArrays(double fps, int64_t n, ResultArrays* r) {
  if (std::abs(fps - kRuntimeFps) < 1e-9 && r->frames == n) return;
  const ResampleGrid grid = MakeResampleGrid(r->frames, kRuntimeFps, fps, n);
  r->joints = ResampleRows(r->joints.data(), kRuntimeJoints * 3, grid);
  r->decoded_joints = ResampleRows(r->decoded_joints.data(), kRuntimeJoints * 3, grid);
  r->noise_variance = ResampleRows(r->noise_variance.data(), kRuntimeJoints, grid);
  // PackState's rotation blocks (6D x kRotationScale) and trans (cm); the joint slots unused.
  constexpr int64_t kKept = StateLayout::kPoseBody.end();
  std::vector<double> x(static_cast<size_t>(r->frames * kKept));
  for (int64_t f = 0; f < r->frames; ++f) {
    double* s = x.data() + f * kKept;
    for (int d = 0; d < 3; ++d) s[d] = r->motion.trans[3 * f + d] * kStateUnitsPerMetre;
    for (int64_t j = 0; j <= StateLayout::kNumPoseJoints; ++j) {
      const double* aa = j == 0 ? r->motion.root_orient.data() + 3 * f
                                : r->motion.pose_body.data() + 3 * (f * StateLayout::kNumPoseJoints + j - 1);
      double R[9], r6[6];
      kernels::AxisAngleToMatrix(aa, R);
      kernels::MatrixToRot6d(R, r6);
      double* dst = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      for (int i = 0; i < 6; ++i) dst[i] = r6[i] * kRotationScale;
    }
  }
  const std::vector<double> y = ResampleRows(x.data(), kKept, grid);
  r->motion.root_orient.assign(static_cast<size_t>(n * 3), 0.0);
  r->motion.pose_body.assign(static_cast<size_t>(n * 63), 0.0);
  r->motion.trans.assign(static_cast<size_t>(n * 3), 0.0);
  for (int64_t f = 0; f < n; ++f) {
    const double* s = y.data() + f * kKept;
    for (int d = 0; d < 3; ++d) r->motion.trans[3 * f + d] = s[d] / kStateUnitsPerMetre;
    for (int64_t j = 0; j <= StateLayout::kNumPoseJoints; ++j) {
      const double* src = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      double r6[6], R[9];
      for (int i = 0; i < 6; ++i) r6[i] = src[i] / kRotationScale;
      kernels::Rot6dToMatrix(r6, R);
      kernels::MatrixToAxisAngle(R, j == 0 ? r->motion.root_orient.data() + 3 * f
                                           : r->motion.pose_body.data() + 3 * (f * StateLayout::kNumPoseJoints + j - 1));
    }
  }
  r->frames = n;
  r->fps = fps;
}

}  // namespace

void RuntimeDenoiseOptions::Validate(const std::string& where) const {
  if (stride < 1) throw MakeError(where, "window stride must be >= 1, got ", stride);
  if (batch_size < 1) throw MakeError(where, "batch size must be >= 1, got ", batch_size);
  if (network_threads < 1) throw MakeError(where, "network threads must be >= 1, got ", network_threads);
  if (inference) inference->Validate(where);
  if (export_fit.enabled) export_fit.Validate(where);
  CheckSegmentSettings(segment_seconds, segment_margin_seconds, where);
}

void CheckRuntimeModelMatchesBody(const RuntimeModel& model, const BodyArrays& body, const std::string& where) {
  const int64_t d = model.prior.state_dim;
  if (d != StateLayout::kDim) {
    throw MakeError(where, "model state_dim ", d, " does not match the body state size ", StateLayout::kDim);
  }
  if (body.num_joints < kRuntimeJoints) {
    throw MakeError(where, "body model has ", body.num_joints, " joints, the denoiser needs >= 22");
  }
}

std::vector<ResultArrays> RuntimeDenoise(const RuntimeModel& model, const BodyArrays& body,
                                         const std::vector<ObservationArrays>& observations,
                                         const std::vector<std::string>& where, const RuntimeDenoiseOptions& options,
                                         std::vector<BodyJointFitSummary>* fits) {
  if (where.size() != observations.size()) {
    throw MakeError("denoise", observations.size(), " observations but ", where.size(), " names");
  }
  options.Validate("denoise options");
  for (const auto& w : where) CheckRuntimeModelMatchesBody(model, body, w);
  const InferenceOptions inference = options.inference.value_or(InferenceOptionsOf(model.config));
  const TemporalFusionOptions fusion = FusionOptionsOf(inference);
  const size_t count = observations.size();
  std::vector<ClipArrays> clips(count);
  std::vector<WindowArrays> windows(count);
  for (size_t k = 0; k < count; ++k) {
    clips[k] = ClipFromObservationArrays(observations[k], body, where[k], inference.canonical_sigma_frames);
    windows[k] = MakeClipWindowArrays(clips[k], model.prior.window, options.stride);
  }
  // Clips of one window length share forward passes (a clip shorter than a window has a
  // window of its own length).
  std::map<int64_t, std::vector<size_t>> by_length;
  for (size_t k = 0; k < count; ++k) by_length[windows[k].length].push_back(k);
  const RestJointBasis basis = body.Basis(kRuntimeJoints);
  std::vector<ResultArrays> results(count);
  for (const auto& [length, members] : by_length) {
    std::vector<const WindowArrays*> parts;
    for (size_t k : members) parts.push_back(&windows[k]);
    const WindowEstimateArrays out =
        RunWindowArrays(*model.network, basis, ConcatWindows(parts), inference.decoder_variance_cm2,
                        fusion.PerFrame(), std::max<int64_t>(1, options.batch_size), std::max(1, options.network_threads));
    int64_t first = 0;
    for (size_t k : members) {
      results[k] = AssembleResultArrays(clips[k], windows[k], Slice(out, first, windows[k].count), fusion);
      first += windows[k].count;
    }
  }
  const BodySkeleton skeleton = body.Skeleton();
  if (fits) fits->assign(count, BodyJointFitSummary{});
  for (size_t k = 0; k < count; ++k) {
    const ObservationArrays& obs = observations[k];
    ToInputRateArrays(obs.fps, obs.frames, &results[k]);
    // The prepared observation's mask, kept by the clip (not prepared a second time).
    results[k].mask = clips[k].input_mask;
    ExportResultArrays(basis, skeleton, options.export_fit, &results[k], fits ? &(*fits)[k] : nullptr);
  }
  return results;
}

ResultArrays RuntimeDenoise(const RuntimeModel& model, const BodyArrays& body, const ObservationArrays& observation,
                            const std::string& where, const RuntimeDenoiseOptions& options, BodyJointFitSummary* fit) {
  std::vector<BodyJointFitSummary> fits;
  ResultArrays r = std::move(RuntimeDenoise(model, body, std::vector<ObservationArrays>{observation},
                                            std::vector<std::string>{where}, options, &fits)[0]);
  if (fit) *fit = fits[0];
  return r;
}

namespace {

std::vector<ClipSegment> SegmentsOf(const ObservationRows& source, const RuntimeDenoiseOptions& options) {
  return PlanDenoiseSegments(source.num_frames(), source.fps(), options.segment_seconds,
                             options.segment_margin_seconds, options.stride);
}

}  // namespace

void RuntimeDenoiseInPieces(const RuntimeModel& model, const BodyArrays& body, const ObservationRows& source,
                            const RuntimeDenoiseOptions& options, const std::function<void(ResultArrays&& piece)>& sink,
                            BodyJointFitSummary* fit) {
  options.Validate("denoise options");
  const std::string& where = source.where();
  const std::vector<ClipSegment> segments = SegmentsOf(source, options);
  if (segments.size() == 1) {
    BodyJointFitSummary whole;
    ResultArrays r = RuntimeDenoise(model, body, source.Frames(0, source.num_frames()), where, options, &whole);
    if (fit) *fit = whole;
    sink(std::move(r));
    return;
  }
  CheckRuntimeModelMatchesBody(model, body, where);
  RuntimeDenoiseOptions segment_options = options;
  segment_options.export_fit.enabled = false;
  const RestJointBasis basis = body.Basis(kRuntimeJoints);
  const BodySkeleton skeleton = body.Skeleton();
  BodyJointFitSummary total;
  ExportContinuation continuation;
  std::vector<double> betas;
  for (const ClipSegment& s : segments) {
    ResultArrays core = [&] {
      ObservationArrays segment = source.Frames(s.begin, s.end);
      if (betas.empty()) betas = ClipBetasArrays(segment, body, where);
      segment.betas = betas;
      const ResultArrays r = RuntimeDenoise(model, body, segment, where, segment_options);
      return SliceResultArrays(r, s.core_begin - s.begin, s.core_end - s.begin);
    }();
    BodyJointFitSummary piece;
    ExportResultArrays(basis, skeleton, options.export_fit, &core, &piece, &continuation);
    total.Add(piece);
    sink(std::move(core));
  }
  if (fit) *fit = total;
}

int64_t RuntimeSegmentCount(const ObservationRows& source, const RuntimeDenoiseOptions& options) {
  return static_cast<int64_t>(SegmentsOf(source, options).size());
}

}  // namespace mdvae
