#include "denoise/denoise_result_assembly.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"
#include "runtime/result_assembly.h"

namespace mdvae {

namespace {

// Rows [first, first + count) of a [W,L,C] tensor as contiguous float64 [count*L*C].
torch::Tensor Rows64(const torch::Tensor& t, int64_t first, int64_t count) {
  return t.narrow(0, first, count).to(torch::kFloat64).contiguous();
}

}  // namespace

// The assembly itself is the runtime's (runtime/result_assembly.h), run on float64 rows of
// the tensors; its arrays become the result's tensors.
DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& w, const WindowEstimates& e,
                                    const TemporalFusionOptions& fusion, int64_t first) {
  torch::NoGradGuard no_grad;
  const int64_t n = clip.num_frames(), count = static_cast<int64_t>(w.starts.size()), L = w.length;
  constexpr int64_t J = 22, C = 3 * J;
  const bool per_frame = fusion.PerFrame();
  if (per_frame && !e.fused.defined()) throw MakeError(clip.name, "per-frame fusion without the windows' estimate");
  const torch::Tensor decoded = Rows64(e.decoded, first, count);
  const torch::Tensor fused = per_frame ? Rows64(e.fused, first, count) : torch::Tensor();
  const torch::Tensor variance = Rows64(e.variance, first, count);
  const torch::Tensor states = Rows64(e.states, first, count);
  if (decoded.numel() != count * L * C || variance.numel() != count * L * J ||
      states.numel() != count * L * StateLayout::kDim || (per_frame && fused.numel() != count * L * C)) {
    throw MakeError("stitch", "values must be [W, L, ...] with W = ", count, " windows");
  }
  const torch::Tensor joints = clip.joints.to(torch::kFloat64).contiguous();
  const torch::Tensor mask = clip.mask.to(torch::kFloat64).contiguous();
  WindowFrames in;
  in.frames = n;
  in.joints = joints.data_ptr<double>();
  in.mask = mask.data_ptr<double>();
  in.starts = &w.starts;
  in.transforms = &w.transforms;
  in.length = L;
  in.states = states.data_ptr<double>();
  in.decoded = decoded.data_ptr<double>();
  in.fused = per_frame ? fused.data_ptr<double>() : nullptr;
  in.variance = variance.data_ptr<double>();
  ResultArrays a;
  AssembleWindowFrames(in, fusion, clip.name, &a);
  const auto tensor = [](const std::vector<double>& v, std::vector<int64_t> shape) {
    torch::Tensor t = torch::empty(shape, torch::kFloat64);
    std::copy(v.begin(), v.end(), t.data_ptr<double>());
    return t;
  };
  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  r.decoded_joints = tensor(a.decoded_joints, {n, J, 3});
  r.noise_variance = tensor(a.noise_variance, {n, J});
  r.joints = tensor(a.joints, {n, J, 3});
  r.motion.root_orient = tensor(a.motion.root_orient, {n, 3});
  r.motion.pose_body = tensor(a.motion.pose_body, {n, 3 * StateLayout::kNumPoseJoints});
  r.motion.trans = tensor(a.motion.trans, {n, 3});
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
