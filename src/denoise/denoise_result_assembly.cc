#include "denoise/denoise_result_assembly.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "kernels/rotation_kernels.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"

namespace mdvae {

namespace {

// Rows [first, first + count) of a [W,L,C] tensor as contiguous float64 [count*L*C].
torch::Tensor Rows64(const torch::Tensor& t, int64_t first, int64_t count) {
  return t.narrow(0, first, count).to(torch::kFloat64).contiguous();
}

// StitchWindows' checks (and messages) and its cross-fade weights [W*L] with each frame's total.
struct Stitch {
  std::vector<double> weight;  // [W*L]
  std::vector<double> total;   // [N]
};
Stitch MakeStitch(const std::vector<int64_t>& starts, int64_t length, int64_t n) {
  if (!std::is_sorted(starts.begin(), starts.end())) throw MakeError("stitch", "window starts must be sorted");
  const torch::Tensor w = CrossFadeWeights(starts, length);
  Stitch s;
  s.weight.assign(w.data_ptr<double>(), w.data_ptr<double>() + w.numel());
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

}  // namespace

// Plain loops over the windows' frames: the same steps as StitchWindows of the inverse
// TransformPointSets / TransformStates, then UnpackState, on contiguous buffers (for a 1-s
// clip hundreds of torch ops on [1,31,...] tensors were the whole cost).
DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& w, const WindowEstimates& e,
                                    const TemporalFusionOptions& fusion, int64_t first) {
  torch::NoGradGuard no_grad;
  const int64_t n = clip.num_frames(), count = static_cast<int64_t>(w.starts.size()), L = w.length;
  constexpr int64_t J = 22, C = 3 * J;
  const bool per_frame = fusion.PerFrame();
  if (per_frame && !e.fused.defined()) throw MakeError(clip.name, "per-frame fusion without the windows' estimate");
  if (static_cast<int64_t>(w.transforms.size()) != count) {
    throw MakeError("stitch", "states must be [W, L, ", StateLayout::kDim, "] with one transform per window");
  }
  const Stitch stitch = MakeStitch(w.starts, L, n);
  const torch::Tensor decoded = Rows64(e.decoded, first, count);
  const torch::Tensor fused = per_frame ? Rows64(e.fused, first, count) : torch::Tensor();
  const torch::Tensor variance = Rows64(e.variance, first, count);
  const torch::Tensor states = Rows64(e.states, first, count);
  if (decoded.numel() != count * L * C || variance.numel() != count * L * J ||
      states.numel() != count * L * StateLayout::kDim || (per_frame && fused.numel() != count * L * C)) {
    throw MakeError("stitch", "values must be [W, L, ...] with W = ", count, " windows");
  }

  // Joints (cm, canonical) -> metres, world; variance as it is; both blended by the weights.
  torch::Tensor decoded_world = torch::zeros({n, J, 3}, torch::kFloat64);
  torch::Tensor fused_world = per_frame ? torch::zeros({n, J, 3}, torch::kFloat64) : torch::Tensor();
  torch::Tensor noise = torch::zeros({n, J}, torch::kFloat64);
  // Stitched world states: trans (3) | root 6D (6) | pose_body 6D (126); the joint slots are not needed.
  constexpr int64_t kKept = StateLayout::kPoseBody.end();
  std::vector<double> x(static_cast<size_t>(n * kKept), 0.0);
  double* pd = decoded_world.data_ptr<double>();
  double* pf = per_frame ? fused_world.data_ptr<double>() : nullptr;
  double* pn = noise.data_ptr<double>();
  const double* sd = decoded.data_ptr<double>();
  const double* sf = per_frame ? fused.data_ptr<double>() : nullptr;
  const double* sv = variance.data_ptr<double>();
  const double* ss = states.data_ptr<double>();
  for (int64_t k = 0; k < count; ++k) {
    const CanonicalTransform inv = w.transforms[k].Inverse();
    const Yaw rz(inv);
    const double o[3] = {inv.origin[0], inv.origin[1], inv.origin[2]};
    const double o_cm[3] = {o[0] * kStateUnitsPerMetre, o[1] * kStateUnitsPerMetre, o[2] * kStateUnitsPerMetre};
    for (int64_t i = 0; i < L; ++i) {
      const int64_t f = w.starts[k] + i, row = k * L + i;
      const double weight = stitch.weight[row];
      double v[3], r[3];
      const auto add_points = [&](const double* src, double* dst) {
        for (int64_t j = 0; j < J; ++j) {
          for (int d = 0; d < 3; ++d) v[d] = src[3 * j + d] / kStateUnitsPerMetre - o[d];
          rz.Rotate(v, r);
          for (int d = 0; d < 3; ++d) dst[3 * j + d] += r[d] * weight;
        }
      };
      add_points(sd + row * C, pd + f * C);
      if (per_frame) add_points(sf + row * C, pf + f * C);
      for (int64_t j = 0; j < J; ++j) pn[f * J + j] += sv[row * J + j] * weight;
      // TransformStates: the pelvis (joint slot 0) moves rigidly, trans keeps its offset from it.
      const double* s = ss + row * StateLayout::kDim;
      double* dst = x.data() + f * kKept;
      const double* pelvis = s + StateLayout::kJoints.offset;
      for (int d = 0; d < 3; ++d) v[d] = pelvis[d] - o_cm[d];
      rz.Rotate(v, r);
      for (int d = 0; d < 3; ++d) dst[d] += (r[d] - (pelvis[d] - s[d])) * weight;
      for (int c = 0; c < 2; ++c) {
        rz.Rotate(s + StateLayout::kRootOrient.offset + 3 * c, r);
        for (int d = 0; d < 3; ++d) dst[StateLayout::kRootOrient.offset + 3 * c + d] += r[d] * weight;
      }
      for (int64_t q = StateLayout::kPoseBody.offset; q < kKept; ++q) dst[q] += s[q] * weight;
    }
  }
  for (int64_t f = 0; f < n; ++f) {
    const double t = stitch.total[f];
    for (int64_t q = 0; q < C; ++q) pd[f * C + q] /= t;
    if (per_frame) for (int64_t q = 0; q < C; ++q) pf[f * C + q] /= t;
    for (int64_t j = 0; j < J; ++j) pn[f * J + j] = pn[f * J + j] / t / (kStateUnitsPerMetre * kStateUnitsPerMetre);
    for (int64_t q = 0; q < kKept; ++q) x[f * kKept + q] /= t;
  }

  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  r.decoded_joints = decoded_world;
  r.noise_variance = noise;
  r.joints = per_frame ? fused_world : TemporalFusion(r.decoded_joints, clip.joints, clip.mask, r.noise_variance, fusion);
  // UnpackState of the stitched states (blended 6D re-projected by Gram-Schmidt).
  r.motion.root_orient = torch::empty({n, 3}, torch::kFloat64);
  r.motion.pose_body = torch::empty({n, 3 * StateLayout::kNumPoseJoints}, torch::kFloat64);
  r.motion.trans = torch::empty({n, 3}, torch::kFloat64);
  double* ro = r.motion.root_orient.data_ptr<double>();
  double* pb = r.motion.pose_body.data_ptr<double>();
  double* tr = r.motion.trans.data_ptr<double>();
  for (int64_t f = 0; f < n; ++f) {
    const double* s = x.data() + f * kKept;
    for (int d = 0; d < 3; ++d) tr[3 * f + d] = s[d] / kStateUnitsPerMetre;
    double r6[6], R[9];
    for (int64_t j = 0; j <= StateLayout::kNumPoseJoints; ++j) {
      const double* src = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      for (int i = 0; i < 6; ++i) r6[i] = src[i] / kRotationScale;
      kernels::Rot6dToMatrix(r6, R);
      kernels::MatrixToAxisAngle(R, j == 0 ? ro + 3 * f : pb + 3 * (f * StateLayout::kNumPoseJoints + j - 1));
    }
  }
  r.motion.betas = clip.betas;
  r.motion.fps = kDefaultTargetFps;
  return r;
}

DenoiseResult ToInputRate(const DenoiseResult& r, double fps, int64_t n) {
  if (std::abs(fps - kDefaultTargetFps) < 1e-9 && r.joints.size(0) == n) return r;
  DenoiseResult out = r;
  out.fps = fps;
  out.joints = ResampleLinear(r.joints, kDefaultTargetFps, fps, n);
  out.decoded_joints = ResampleLinear(r.decoded_joints, kDefaultTargetFps, fps, n);
  out.noise_variance = ResampleLinear(r.noise_variance, kDefaultTargetFps, fps, n);
  const auto dummy_joints = torch::zeros({r.motion.num_frames(), 22, 3}, torch::kFloat64);
  const auto x = PackState(r.motion.root_orient, r.motion.pose_body, r.motion.trans, dummy_joints);
  const UnpackedState u = UnpackState(ResampleLinear(x, kDefaultTargetFps, fps, n));
  out.motion.root_orient = u.root_orient.contiguous();
  out.motion.pose_body = u.pose_body.contiguous();
  out.motion.trans = u.trans.contiguous();
  out.motion.fps = fps;
  return out;
}

DenoiseResult FinishObservationResult(const DenoiseResult& r30, const Observation& obs, const std::string& where) {
  DenoiseResult r = ToInputRate(r30, obs.fps, obs.num_frames());
  r.mask = PrepareObservation(obs, where).mask;
  return r;
}

DenoiseResult FinishSequenceResult(const DenoiseResult& r30, const MotionSequence& seq) {
  DenoiseResult r = ToInputRate(r30, seq.fps, seq.num_frames());
  r.mask = torch::ones({seq.num_frames(), 22}, torch::kBool);
  if (seq.has_hands()) r.motion.pose_hand = seq.pose_hand;
  r.motion.gender = seq.gender;
  return r;
}

}  // namespace mdvae
