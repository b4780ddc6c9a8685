#include "denoise/denoise_result_assembly.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"

namespace mdvae {

TemporalFusionOptions FusionOptionsOf(const DenoiserConfig& config) {
  TemporalFusionOptions o;
  o.observation_sigma_frames = config.fusion_observation_sigma_frames;
  o.decoder_sigma_frames = config.fusion_decoder_sigma_frames;
  o.decoder_variance = config.decoder_variance_cm2 / (kStateUnitsPerMetre * kStateUnitsPerMetre);
  return o;
}

DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& w, const WindowEstimates& e,
                                    const TemporalFusionOptions& fusion, int64_t first) {
  torch::NoGradGuard no_grad;
  const int64_t n = clip.num_frames(), count = static_cast<int64_t>(w.starts.size());
  const auto rows = [&](const torch::Tensor& t) { return t.narrow(0, first, count); };
  // Decoded (and, for the per-frame fusion, fused) joints go to the world together, then one
  // stitch for everything; the temporal fusion then runs on the stitched clip.
  const bool per_frame = fusion.PerFrame();
  if (per_frame && !e.fused.defined()) throw MakeError(clip.name, "per-frame fusion without the windows' estimate");
  const int64_t sets = per_frame ? 2 : 1;
  const auto joints = (per_frame ? torch::stack({rows(e.decoded), rows(e.fused)}, 2) : rows(e.decoded).unsqueeze(2))
                          .reshape({count, w.length, 22 * sets, 3});
  const auto world = TransformPointSets(InverseTransforms(w.transforms), joints.to(torch::kFloat64) / kStateUnitsPerMetre)
                         .reshape({count, w.length, 66 * sets});
  const auto all = torch::cat({world, rows(e.variance).to(torch::kFloat64)}, -1);  // [W,L,66 sets + 22]
  const auto stitched = StitchWindows(all, w.starts, n);
  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  const auto sets_view = stitched.narrow(1, 0, 66 * sets).view({n, sets, 22, 3});
  r.decoded_joints = sets_view.select(1, 0).contiguous();
  r.noise_variance = stitched.narrow(1, 66 * sets, 22) / (kStateUnitsPerMetre * kStateUnitsPerMetre);
  r.joints = per_frame ? sets_view.select(1, 1).contiguous()
                       : TemporalFusion(r.decoded_joints, clip.joints, clip.mask, r.noise_variance, fusion);
  const auto states = StitchStateWindows(rows(e.states).to(torch::kFloat64), w.starts, w.transforms, n);
  const UnpackedState u = UnpackState(states);
  r.motion.root_orient = u.root_orient.contiguous();
  r.motion.pose_body = u.pose_body.contiguous();
  r.motion.trans = u.trans.contiguous();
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
