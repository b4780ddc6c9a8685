#include "runtime/clip_arrays.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "kernels/clip_states.h"
#include "kernels/resample_grid.h"
#include "kernels/rotation_kernels.h"
#include "kernels/shape_from_joints.h"
#include "kernels/state_layout.h"

namespace mdvae {
namespace {

constexpr int64_t kClipJoints = 22;
constexpr double kClipFps = 30.0;  // motion/resample.h kDefaultTargetFps

// WindowStarts (motion/windows.h) with cover_end.
std::vector<int64_t> Starts(int64_t n, int64_t frames, int64_t stride) {
  const int64_t length = frames + 1;
  std::vector<int64_t> starts;
  for (int64_t s = 0; s + length <= n; s += stride) starts.push_back(s);
  if (!starts.empty() && starts.back() + length < n) starts.push_back(n - length);
  return starts;
}

// The prepared observation at 30 Hz: joints, mask and the input-rate mask; betas not set.
ClipArrays ClipFramesAt30Hz(const ObservationArrays& prepared, const std::string& where) {
  ClipArrays clip;
  clip.name = where;
  clip.input_mask = prepared.mask;
  if (std::abs(prepared.fps - kClipFps) < 1e-9) {
    clip.frames = prepared.frames;
    clip.joints = prepared.joints;
    clip.mask = prepared.mask;
  } else {
    // Linear in time; a resampled entry is observed only if every input frame it blends is.
    const ResampleGrid grid = MakeResampleGrid(prepared.frames, prepared.fps, kClipFps);
    clip.frames = grid.size();
    clip.joints = ResampleRows(prepared.joints.data(), kClipJoints * 3, grid);
    std::vector<double> m(prepared.mask.begin(), prepared.mask.end());
    const std::vector<double> blended = ResampleRows(m.data(), kClipJoints, grid);
    clip.mask.resize(blended.size());
    for (size_t i = 0; i < blended.size(); ++i) clip.mask[i] = blended[i] >= 1.0 - 1e-9;
  }
  if (clip.frames < 2) throw MakeError(where, "clip too short: ", clip.frames, " frame(s) at 30 Hz, need >= 2");
  return clip;
}

// The observation's betas, else the shape fitted once from the bone lengths
// (kernels/shape_from_joints.h).
std::vector<double> BetasOf(const ObservationArrays& prepared, const ClipArrays& clip, const RestJointBasis& basis) {
  if (!prepared.betas.empty()) return prepared.betas;
  std::vector<char> m(clip.mask);
  return FitBetasToBoneLengthsFrames(basis, clip.joints.data(), reinterpret_cast<const bool*>(m.data()), clip.frames);
}

}  // namespace

std::vector<double> ClipBetasArrays(const ObservationArrays& obs, const BodyArrays& body, const std::string& where) {
  const ObservationArrays prepared = PrepareObservationArrays(obs, where);
  return BetasOf(prepared, ClipFramesAt30Hz(prepared, where), body.Basis(kClipJoints));
}

ClipArrays ClipFromObservationArrays(const ObservationArrays& obs, const BodyArrays& body, const std::string& where,
                                     double canonical_sigma_frames) {
  const ObservationArrays prepared = PrepareObservationArrays(obs, where);
  ClipArrays clip = ClipFramesAt30Hz(prepared, where);
  const int64_t n = clip.frames;
  const RestJointBasis basis = body.Basis(kClipJoints);
  clip.betas = BetasOf(prepared, clip, basis);
  // The IK reads the filled joints of every joint observed somewhere in the clip.
  std::vector<char> any(kClipJoints, 0);
  for (int64_t i = 0; i < n * kClipJoints; ++i) any[i % kClipJoints] |= clip.mask[i];
  std::vector<double> weights(static_cast<size_t>(n * kClipJoints));
  for (int64_t i = 0; i < n * kClipJoints; ++i) weights[i] = any[i % kClipJoints] ? 1.0 : 0.0;
  const auto k = static_cast<int64_t>(clip.betas.size());
  clip.states = AnalyticIkStateFrames(basis, clip.joints.data(), weights.data(), n, clip.betas.data(), k);
  if (canonical_sigma_frames > 0) {
    clip.frame_transforms = SmoothedRootCanonicalTransformFrames(basis, clip.joints.data(), weights.data(), n,
                                                                 clip.betas.data(), k, canonical_sigma_frames);
  }
  return clip;
}

WindowArrays MakeClipWindowArrays(const ClipArrays& clip, int64_t T, int64_t stride) {
  const int64_t n = clip.frames;
  if (n < 2) throw MakeError(clip.name, "clip too short: ", n, " frame(s), need >= 2");
  if (stride > T) {
    // Windows hold T+1 frames: a longer stride leaves frames with no estimate.
    throw MakeError(clip.name, "window stride ", stride, " is longer than the model's window of ", T,
                    " frames; use a stride of 1..", T);
  }
  if (stride < 1) throw MakeError("windows", "stride must be >= 1, got ", stride);
  const int64_t frames = std::min<int64_t>(T, n - 1);
  constexpr int64_t D = StateLayout::kDim, C = kClipJoints * 3;
  WindowArrays w;
  w.length = frames + 1;
  w.starts = Starts(n, frames, stride);
  w.count = static_cast<int64_t>(w.starts.size());
  const int64_t L = w.length;
  for (int64_t s : w.starts) {
    if (!clip.frame_transforms.empty()) {
      w.transforms.push_back(clip.frame_transforms[s]);
    } else {
      // The training rule: the window's own first state (CanonicalTransformsOfStates).
      const float* x = clip.states.data() + s * D;
      double r6[6];
      for (int i = 0; i < 6; ++i) r6[i] = static_cast<double>(x[StateLayout::kRootOrient.offset + i]) / kRotationScale;
      double Rm[9];
      kernels::Rot6dToMatrix(r6, Rm);
      const float* pelvis = x + StateLayout::kJoints.offset;
      w.transforms.push_back(CanonicalTransformFromAxes(Rm[2], Rm[5], Rm[0], Rm[3], pelvis[0] / kStateUnitsPerMetre,
                                                        pelvis[1] / kStateUnitsPerMetre));
    }
  }
  w.states.resize(static_cast<size_t>(w.count * L * D));
  w.y.resize(static_cast<size_t>(w.count * L * C));
  w.mask.resize(static_cast<size_t>(w.count * L * C));
  for (int64_t k = 0; k < w.count; ++k) {
    const CanonicalTransform& t = w.transforms[k];
    const double c = std::cos(t.yaw), s = std::sin(t.yaw);
    // TransformStates in the states' float32 (RotationsOf and OriginsOf in that dtype).
    const float R[9] = {static_cast<float>(c), static_cast<float>(-s), 0.0f, static_cast<float>(s),
                        static_cast<float>(c), 0.0f, 0.0f, 0.0f, 1.0f};
    const float o[3] = {static_cast<float>(t.origin[0] * kStateUnitsPerMetre),
                        static_cast<float>(t.origin[1] * kStateUnitsPerMetre),
                        static_cast<float>(t.origin[2] * kStateUnitsPerMetre)};
    const auto rotate = [&](const float* v, float* out) {
      for (int a = 0; a < 3; ++a) out[a] = v[0] * R[3 * a] + v[1] * R[3 * a + 1] + v[2] * R[3 * a + 2];
    };
    for (int64_t i = 0; i < L; ++i) {
      const int64_t f = w.starts[k] + i, row = k * L + i;
      const float* x = clip.states.data() + f * D;
      float* out = w.states.data() + row * D;
      std::copy_n(x, D, out);
      const float* pelvis = x + StateLayout::kJoints.offset;
      float v[3], r[3];
      for (int d = 0; d < 3; ++d) v[d] = pelvis[d] - o[d];
      rotate(v, r);
      for (int d = 0; d < 3; ++d) out[StateLayout::kTrans.offset + d] = r[d] - (pelvis[d] - x[StateLayout::kTrans.offset + d]);
      for (int b = 0; b < 2; ++b) rotate(x + StateLayout::kRootOrient.offset + 3 * b, out + StateLayout::kRootOrient.offset + 3 * b);
      for (int64_t j = 0; j < kClipJoints; ++j) {
        const float* p = x + StateLayout::kJoints.offset + 3 * j;
        for (int d = 0; d < 3; ++d) v[d] = p[d] - o[d];
        rotate(v, out + StateLayout::kJoints.offset + 3 * j);
      }
      // TransformPointSets of the world joints in float64, then cm, then float32.
      for (int64_t j = 0; j < kClipJoints; ++j) {
        const double* p = clip.joints.data() + (f * kClipJoints + j) * 3;
        const double q[3] = {p[0] - t.origin[0], p[1] - t.origin[1], p[2] - t.origin[2]};
        const double rr[3] = {q[0] * c + q[1] * -s, q[0] * s + q[1] * c, q[2]};
        for (int d = 0; d < 3; ++d) {
          w.y[row * C + 3 * j + d] = static_cast<float>(rr[d] * kStateUnitsPerMetre);
          w.mask[row * C + 3 * j + d] = clip.mask[f * kClipJoints + j] ? 1.0f : 0.0f;
        }
      }
    }
  }
  w.betas = clip.betas.empty() ? 1 : static_cast<int64_t>(clip.betas.size());
  w.window_betas.assign(static_cast<size_t>(w.count * w.betas), 0.0f);
  for (int64_t k = 0; k < w.count; ++k) {
    for (size_t b = 0; b < clip.betas.size(); ++b) w.window_betas[k * w.betas + b] = static_cast<float>(clip.betas[b]);
  }
  return w;
}

}  // namespace mdvae
