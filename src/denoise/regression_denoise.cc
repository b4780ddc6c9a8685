#include "denoise/regression_denoise.h"

#include <cmath>

#include "common/error.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
#include "io/npz.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// Per-window canonical [W,L,22,3] cm -> world metres.
torch::Tensor WindowJointsToWorld(const torch::Tensor& cm, const ClipWindows& w) {
  std::vector<torch::Tensor> out;
  for (size_t k = 0; k < w.starts.size(); ++k) {
    out.push_back(TransformPoints(w.transforms[k].Inverse(),
                                  cm[k].to(torch::kFloat64).reshape({w.length, 22, 3}) / kStateUnitsPerMetre));
  }
  return torch::stack(out);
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

DenoiseResult DenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                          const DenoiseOptions& options) {
  CheckModelMatchesBody(model, body, clip.name);
  torch::NoGradGuard no_grad;
  model->eval();
  const int64_t n = clip.num_frames();
  const ClipWindows w = MakeClipWindows(clip, model->config().window, options.stride, true);
  const int64_t count = static_cast<int64_t>(w.starts.size());
  std::vector<torch::Tensor> states, decoded, fused, variance;
  for (int64_t s = 0; s < count; s += options.batch_size) {
    const int64_t len = std::min<int64_t>(options.batch_size, count - s);
    const DenoiserBatch b = SelectBatch(w.batch, torch::arange(s, s + len));
    const DenoiserOutput out = model->Forward(b, false);
    const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);  // [B,L,D] frames 0..T
    const auto m = StateJointsCm(body, x, b.betas);                    // [B,L,66]
    const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);  // cm^2
    states.push_back(x);
    decoded.push_back(m);
    fused.push_back(FuseEstimate(m, b.y, b.mask, v, 1.0));
    variance.push_back(v.reshape({len, w.length, 22, 3}).mean(-1));
  }
  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  r.joints = StitchWindows(WindowJointsToWorld(torch::cat(fused), w), w.starts, n);
  r.decoded_joints = StitchWindows(WindowJointsToWorld(torch::cat(decoded), w), w.starts, n);
  r.noise_variance = StitchWindows(torch::cat(variance).to(torch::kFloat64), w.starts, n) /
                     (kStateUnitsPerMetre * kStateUnitsPerMetre);
  const auto world = StitchStateWindows(torch::cat(states).to(torch::kFloat64), w.starts, w.transforms, n);
  const UnpackedState u = UnpackState(world);
  r.motion.root_orient = u.root_orient.contiguous();
  r.motion.pose_body = u.pose_body.contiguous();
  r.motion.trans = u.trans.contiguous();
  r.motion.betas = clip.betas;
  r.motion.fps = kDefaultTargetFps;
  return r;
}

namespace {

// 30 Hz results -> the input's rate and n frames (states blended linearly, rotations
// re-projected by UnpackState's Gram-Schmidt).
DenoiseResult ToInputRate(const DenoiseResult& r, const BodyModel& body, double fps, int64_t n) {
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

DenoiseResult RegressionDenoise(MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                                const std::string& where, const DenoiseOptions& options) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromObservation(obs, body, where, options.ik);
  DenoiseResult r = ToInputRate(DenoiseClip(model, body, clip, options), body, obs.fps, obs.num_frames());
  r.mask = PrepareObservation(obs, where).mask;
  return r;
}

DenoiseResult RegressionDenoiseSequence(MotionDenoiser& model, const BodyModel& body,
                                        const MotionSequence& seq, const std::string& where,
                                        const DenoiseOptions& options) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromSequence(seq, body, where);
  DenoiseResult r = ToInputRate(DenoiseClip(model, body, clip, options), body, seq.fps, seq.num_frames());
  r.mask = torch::ones({seq.num_frames(), 22}, torch::kBool);
  if (seq.has_hands()) r.motion.pose_hand = seq.pose_hand;
  r.motion.gender = seq.gender;
  return r;
}

void WriteDenoiseResult(const std::string& path, const DenoiseResult& r) {
  Npz extra;
  extra.Set("joints", r.joints.to(torch::kFloat64).contiguous());
  extra.Set("decoded_joints", r.decoded_joints.to(torch::kFloat64).contiguous());
  extra.Set("noise_variance", r.noise_variance.to(torch::kFloat64).contiguous());
  extra.Set("mask", r.mask.to(torch::kUInt8).contiguous());
  extra.Set("fps", torch::tensor(r.fps, torch::kFloat64));
  WriteAmass(path, r.motion, &extra);
}

}  // namespace mdvae
