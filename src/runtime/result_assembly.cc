#include "runtime/result_assembly.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "kernels/cross_fade.h"
#include "kernels/rotation_kernels.h"
#include "kernels/state_layout.h"

namespace mdvae {
namespace {

constexpr double kAssemblyFps = 30.0;

// StitchWindows' checks (and messages) and its cross-fade weights [W*L] with each frame's total.
struct Stitch {
  std::vector<double> weight;  // [W*L]
  std::vector<double> total;   // [N]
};
Stitch MakeStitch(const std::vector<int64_t>& starts, int64_t length, int64_t n) {
  if (!std::is_sorted(starts.begin(), starts.end())) throw MakeError("stitch", "window starts must be sorted");
  Stitch s;
  s.weight = CrossFadeWeightRows(starts, length);
  s.total.assign(static_cast<size_t>(n), 0.0);
  for (size_t k = 0; k < starts.size(); ++k) {
    if (starts[k] < 0 || starts[k] + length > n) {
      throw MakeError("stitch", "window ", k, " (frames ", starts[k], "..", starts[k] + length - 1, ") runs past the ", n,
                      " frames");
    }
    for (int64_t i = 0; i < length; ++i) s.total[starts[k] + i] += s.weight[k * length + i];
  }
  for (int64_t f = 0; f < n; ++f) {
    if (s.total[f] == 0) throw MakeError("stitch", "frame ", f, " is covered by no window");
  }
  return s;
}

// Rz(yaw) of a transform as (cos, sin), the entries RotationsOf builds.
struct Yaw {
  double c, s;
  explicit Yaw(const CanonicalTransform& t) : c(std::cos(t.yaw)), s(std::sin(t.yaw)) {}
  void Rotate(const double* v, double* out) const {
    out[0] = c * v[0] - s * v[1];
    out[1] = s * v[0] + c * v[1];
    out[2] = v[2];
  }
};

std::vector<double> Float64(const std::vector<float>& v) { return std::vector<double>(v.begin(), v.end()); }

}  // namespace

// Plain loops over the windows' frames: the same steps as StitchWindows of the inverse
// TransformPointSets / TransformStates, then UnpackState, on contiguous buffers (for a 1-s
// clip hundreds of torch ops on [1,31,...] tensors were the whole cost).
void AssembleWindowFrames(const WindowFrames& in, const TemporalFusionOptions& fusion, const std::string& where,
                          ResultArrays* r) {
  const int64_t n = in.frames, count = static_cast<int64_t>(in.starts->size()), L = in.length;
  constexpr int64_t J = 22, C = 3 * J;
  const bool per_frame = fusion.PerFrame();
  if (per_frame && in.fused == nullptr) throw MakeError(where, "per-frame fusion without the windows' estimate");
  if (static_cast<int64_t>(in.transforms->size()) != count) {
    throw MakeError("stitch", "states must be [W, L, ", StateLayout::kDim, "] with one transform per window");
  }
  const Stitch stitch = MakeStitch(*in.starts, L, n);
  // Joints (cm, canonical) -> metres, world; variance as it is; both blended by the weights.
  std::vector<double> decoded(static_cast<size_t>(n * C), 0.0), fused(per_frame ? n * C : 0, 0.0);
  std::vector<double> noise(static_cast<size_t>(n * J), 0.0);
  // Stitched world states: trans (3) | root 6D (6) | pose_body 6D (126); the joint slots are not needed.
  constexpr int64_t kKept = StateLayout::kPoseBody.end();
  std::vector<double> x(static_cast<size_t>(n * kKept), 0.0);
  for (int64_t k = 0; k < count; ++k) {
    const CanonicalTransform inv = (*in.transforms)[k].Inverse();
    const Yaw rz(inv);
    const double o[3] = {inv.origin[0], inv.origin[1], inv.origin[2]};
    const double o_cm[3] = {o[0] * kStateUnitsPerMetre, o[1] * kStateUnitsPerMetre, o[2] * kStateUnitsPerMetre};
    for (int64_t i = 0; i < L; ++i) {
      const int64_t f = (*in.starts)[k] + i, row = k * L + i;
      const double weight = stitch.weight[row];
      double v[3], rr[3];
      const auto add_points = [&](const double* src, double* dst) {
        for (int64_t j = 0; j < J; ++j) {
          for (int d = 0; d < 3; ++d) v[d] = src[3 * j + d] / kStateUnitsPerMetre - o[d];
          rz.Rotate(v, rr);
          for (int d = 0; d < 3; ++d) dst[3 * j + d] += rr[d] * weight;
        }
      };
      add_points(in.decoded + row * C, decoded.data() + f * C);
      if (per_frame) add_points(in.fused + row * C, fused.data() + f * C);
      for (int64_t j = 0; j < J; ++j) noise[f * J + j] += in.variance[row * J + j] * weight;
      // TransformStates: the pelvis (joint slot 0) moves rigidly, trans keeps its offset from it.
      const double* s = in.states + row * StateLayout::kDim;
      double* dst = x.data() + f * kKept;
      const double* pelvis = s + StateLayout::kJoints.offset;
      for (int d = 0; d < 3; ++d) v[d] = pelvis[d] - o_cm[d];
      rz.Rotate(v, rr);
      for (int d = 0; d < 3; ++d) dst[d] += (rr[d] - (pelvis[d] - s[d])) * weight;
      for (int c = 0; c < 2; ++c) {
        rz.Rotate(s + StateLayout::kRootOrient.offset + 3 * c, rr);
        for (int d = 0; d < 3; ++d) dst[StateLayout::kRootOrient.offset + 3 * c + d] += rr[d] * weight;
      }
      for (int64_t q = StateLayout::kPoseBody.offset; q < kKept; ++q) dst[q] += s[q] * weight;
    }
  }
  for (int64_t f = 0; f < n; ++f) {
    const double t = stitch.total[f];
    for (int64_t q = 0; q < C; ++q) decoded[f * C + q] /= t;
    if (per_frame) for (int64_t q = 0; q < C; ++q) fused[f * C + q] /= t;
    for (int64_t j = 0; j < J; ++j) noise[f * J + j] = noise[f * J + j] / t / (kStateUnitsPerMetre * kStateUnitsPerMetre);
    for (int64_t q = 0; q < kKept; ++q) x[f * kKept + q] /= t;
  }
  r->frames = n;
  r->fps = kAssemblyFps;
  r->decoded_joints = std::move(decoded);
  r->noise_variance = std::move(noise);
  if (per_frame) {
    r->joints = std::move(fused);
  } else {
    r->joints.assign(static_cast<size_t>(n * C), 0.0);
    TemporalFusionFrames(r->decoded_joints.data(), in.joints, in.mask, r->noise_variance.data(), n, J, fusion,
                         r->joints.data());
  }
  // UnpackState of the stitched states (blended 6D re-projected by Gram-Schmidt).
  r->motion.root_orient.assign(static_cast<size_t>(n * 3), 0.0);
  r->motion.pose_body.assign(static_cast<size_t>(n * 3 * StateLayout::kNumPoseJoints), 0.0);
  r->motion.trans.assign(static_cast<size_t>(n * 3), 0.0);
  for (int64_t f = 0; f < n; ++f) {
    const double* s = x.data() + f * kKept;
    for (int d = 0; d < 3; ++d) r->motion.trans[3 * f + d] = s[d] / kStateUnitsPerMetre;
    double r6[6], R[9];
    for (int64_t j = 0; j <= StateLayout::kNumPoseJoints; ++j) {
      const double* src = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      for (int i = 0; i < 6; ++i) r6[i] = src[i] / kRotationScale;
      kernels::Rot6dToMatrix(r6, R);
      kernels::MatrixToAxisAngle(R, j == 0 ? r->motion.root_orient.data() + 3 * f
                                           : r->motion.pose_body.data() + 3 * (f * StateLayout::kNumPoseJoints + j - 1));
    }
  }
}

ResultArrays AssembleResultArrays(const ClipArrays& clip, const WindowArrays& windows,
                                  const WindowEstimateArrays& e, const TemporalFusionOptions& fusion) {
  const std::vector<double> states = Float64(e.states), decoded = Float64(e.decoded), fused = Float64(e.fused),
                            variance = Float64(e.variance);
  const std::vector<double> mask(clip.mask.begin(), clip.mask.end());
  WindowFrames in;
  in.frames = clip.frames;
  in.joints = clip.joints.data();
  in.mask = mask.data();
  in.starts = &windows.starts;
  in.transforms = &windows.transforms;
  in.length = windows.length;
  in.states = states.data();
  in.decoded = decoded.data();
  in.fused = e.fused.empty() ? nullptr : fused.data();
  in.variance = variance.data();
  ResultArrays r;
  AssembleWindowFrames(in, fusion, clip.name, &r);
  r.mask = clip.mask;
  r.motion.betas = clip.betas;
  return r;
}

}  // namespace mdvae
