#include "fitting/denoise_result_assembly.h"

#include <cmath>
#include <vector>

#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"

namespace mdvae {
namespace {

// Per-window canonical [W,L,66] cm -> world metres [W,L,22,3].
torch::Tensor WindowJointsToWorld(const torch::Tensor& cm, const ClipWindows& w) {
  std::vector<torch::Tensor> out;
  for (size_t k = 0; k < w.starts.size(); ++k) {
    out.push_back(TransformPoints(w.transforms[k].Inverse(),
                                  cm[k].to(torch::kFloat64).reshape({w.length, 22, 3}) / kStateUnitsPerMetre));
  }
  return torch::stack(out);
}

// 30 Hz -> fps with n frames (states blended linearly, rotations re-projected by UnpackState).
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

}  // namespace

DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& w,
                                    const WindowEstimates& e) {
  torch::NoGradGuard no_grad;
  const int64_t n = clip.num_frames();
  const int64_t count = static_cast<int64_t>(w.starts.size());
  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  r.joints = StitchWindows(WindowJointsToWorld(e.fused, w), w.starts, n);
  r.decoded_joints = StitchWindows(WindowJointsToWorld(e.decoded, w), w.starts, n);
  const auto variance = e.variance.to(torch::kFloat64).reshape({count, w.length, 22, 3}).mean(-1);
  r.noise_variance = StitchWindows(variance, w.starts, n) / (kStateUnitsPerMetre * kStateUnitsPerMetre);
  const auto world = StitchStateWindows(e.states.to(torch::kFloat64), w.starts, w.transforms, n);
  const UnpackedState u = UnpackState(world);
  r.motion.root_orient = u.root_orient.contiguous();
  r.motion.pose_body = u.pose_body.contiguous();
  r.motion.trans = u.trans.contiguous();
  r.motion.betas = clip.betas;
  r.motion.fps = kDefaultTargetFps;
  return r;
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
