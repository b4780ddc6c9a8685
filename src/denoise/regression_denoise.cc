#include "denoise/regression_denoise.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <map>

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

// Per-window canonical points [W,L,P,3] (any float dtype) -> world metres, float64, for
// all windows at once: canonical q = Rz(yaw) (p - o), so p = Rz(yaw)^T q + o, i.e. for row
// vectors p = q Rz(yaw) + o.
torch::Tensor WindowPointsToWorld(const torch::Tensor& canonical_m, const ClipWindows& w) {
  const int64_t count = canonical_m.size(0);
  std::vector<double> rot(9 * count), origin(3 * count);
  for (int64_t k = 0; k < count; ++k) {
    const CanonicalTransform& t = w.transforms[k];
    const double c = std::cos(t.yaw), s = std::sin(t.yaw);
    const double r[9] = {c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0};
    std::copy(r, r + 9, rot.begin() + 9 * k);
    std::copy(t.origin.begin(), t.origin.end(), origin.begin() + 3 * k);
  }
  const auto rz = torch::from_blob(rot.data(), {count, 1, 3, 3}, torch::kFloat64);
  const auto o = torch::from_blob(origin.data(), {count, 1, 1, 3}, torch::kFloat64);
  return torch::matmul(canonical_m.to(torch::kFloat64), rz) + o;  // [W,L,P,3]
}

// The network's per-window outputs of a batch of windows (frames 0..T, canonical cm).
struct WindowOutputs {
  torch::Tensor states;    // [W,L,D]
  torch::Tensor decoded;   // [W,L,66] M_beta(states)
  torch::Tensor fused;     // [W,L,66] Eq. 11
  torch::Tensor variance;  // [W,L,22] E[v], cm^2
};

WindowOutputs RunWindows(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                         int64_t batch_size) {
  const int64_t count = batch.states.size(0), length = batch.states.size(1);
  std::vector<torch::Tensor> states, decoded, fused, variance;
  for (int64_t s = 0; s < count; s += batch_size) {
    const int64_t len = std::min<int64_t>(batch_size, count - s);
    const DenoiserBatch b = len == count ? batch
                                         : DenoiserBatch{batch.states.narrow(0, s, len), batch.y.narrow(0, s, len),
                                                         batch.mask.narrow(0, s, len), batch.betas.narrow(0, s, len)};
    const DenoiserOutput out = model->Forward(b, false);
    const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);  // [B,L,D] frames 0..T
    const auto m = StateJointsCm(body, x, b.betas);                    // [B,L,66]
    const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);  // cm^2
    states.push_back(x);
    decoded.push_back(m);
    fused.push_back(FuseEstimate(m, b.y, b.mask, v, 1.0));
    variance.push_back(v.reshape({len, length, 22, 3}).mean(-1));
  }
  const auto cat = [](std::vector<torch::Tensor>& v) { return v.size() == 1 ? v[0] : torch::cat(v); };
  return {cat(states), cat(decoded), cat(fused), cat(variance)};
}

// One clip's result from its windows' outputs (rows [first, first + W) of `out`).
DenoiseResult StitchClip(const ObservationClip& clip, const ClipWindows& w, const WindowOutputs& out,
                         int64_t first) {
  const int64_t n = clip.num_frames(), count = static_cast<int64_t>(w.starts.size());
  const auto rows = [&](const torch::Tensor& t) { return t.narrow(0, first, count); };
  // Fused and decoded joints go to the world together, then one stitch for everything.
  const auto joints = torch::stack({rows(out.fused), rows(out.decoded)}, 2).reshape({count, w.length, 44, 3});
  const auto world = WindowPointsToWorld(joints.to(torch::kFloat64) / kStateUnitsPerMetre, w).reshape({count, w.length, 132});
  const auto all = torch::cat({world, rows(out.variance).to(torch::kFloat64)}, -1);  // [W,L,154]
  const auto stitched = StitchWindows(all, w.starts, n);
  DenoiseResult r;
  r.fps = kDefaultTargetFps;
  r.mask = clip.mask;
  const auto pair = stitched.narrow(1, 0, 132).view({n, 2, 22, 3});
  r.joints = pair.select(1, 0).contiguous();
  r.decoded_joints = pair.select(1, 1).contiguous();
  r.noise_variance = stitched.narrow(1, 132, 22) / (kStateUnitsPerMetre * kStateUnitsPerMetre);
  const auto states = StitchStateWindows(rows(out.states).to(torch::kFloat64), w.starts, w.transforms, n);
  const UnpackedState u = UnpackState(states);
  r.motion.root_orient = u.root_orient.contiguous();
  r.motion.pose_body = u.pose_body.contiguous();
  r.motion.trans = u.trans.contiguous();
  r.motion.betas = clip.betas;
  r.motion.fps = kDefaultTargetFps;
  return r;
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

std::vector<DenoiseResult> DenoiseClips(MotionDenoiser& model, const BodyModel& body,
                                        const std::vector<ObservationClip>& clips, const DenoiseOptions& options) {
  for (const auto& clip : clips) CheckModelMatchesBody(model, body, clip.name);
  // NoGradGuard rather than InferenceMode: results may feed autograd later (latent_fit's
  // warm start), and inference tensors cannot be saved for backward.
  torch::NoGradGuard no_grad;
  model->eval();
  // The per-clip work around the forward passes (windows, stitching) is many small ops:
  // clips run on the intra-op threads side by side (their torch ops then run inline).
  const int64_t count = static_cast<int64_t>(clips.size());
  std::vector<ClipWindows> windows(clips.size());
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    torch::NoGradGuard worker_no_grad;  // thread-local
    for (int64_t c = begin; c < end; ++c) {
      windows[c] = MakeClipWindows(clips[c], model->config().window, options.stride, true);
    }
  });
  // Clips of one window length share forward passes (a clip shorter than a window has a
  // window of its own length).
  std::map<int64_t, std::vector<size_t>> by_length;
  for (size_t c = 0; c < clips.size(); ++c) by_length[windows[c].length].push_back(c);
  std::vector<DenoiseResult> results(clips.size());
  for (const auto& [length, members] : by_length) {
    std::vector<DenoiserBatch> batches;
    for (size_t c : members) batches.push_back(windows[c].batch);
    const DenoiserBatch batch = batches.size() == 1 ? batches[0] : ConcatBatches(batches);
    const WindowOutputs out = RunWindows(model, body, batch, std::max<int64_t>(1, options.batch_size));
    std::vector<int64_t> first(members.size() + 1, 0);
    for (size_t m = 0; m < members.size(); ++m) {
      first[m + 1] = first[m] + static_cast<int64_t>(windows[members[m]].starts.size());
    }
    at::parallel_for(0, static_cast<int64_t>(members.size()), 1, [&](int64_t begin, int64_t end) {
      torch::NoGradGuard worker_no_grad;
      for (int64_t m = begin; m < end; ++m) {
        results[members[m]] = StitchClip(clips[members[m]], windows[members[m]], out, first[m]);
      }
    });
  }
  return results;
}

DenoiseResult DenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                          const DenoiseOptions& options) {
  return std::move(DenoiseClips(model, body, {clip}, options)[0]);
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

std::vector<DenoiseResult> RegressionDenoiseBatch(MotionDenoiser& model, const BodyModel& body,
                                                  const std::vector<Observation>& observations,
                                                  const std::vector<std::string>& where,
                                                  const DenoiseOptions& options) {
  if (where.size() != observations.size()) {
    throw MakeError("regression denoise", observations.size(), " observations but ", where.size(), " names");
  }
  for (const auto& w : where) CheckModelMatchesBody(model, body, w);
  // Clips are independent: the IK and packing of each run on the intra-op threads side by
  // side (an error in any clip is rethrown here).
  const int64_t count = static_cast<int64_t>(observations.size());
  std::vector<ObservationClip> clips(observations.size());
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    for (int64_t k = begin; k < end; ++k) clips[k] = ClipFromObservation(observations[k], body, where[k], options.ik);
  });
  std::vector<DenoiseResult> results = DenoiseClips(model, body, clips, options);
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    torch::NoGradGuard worker_no_grad;
    for (int64_t k = begin; k < end; ++k) {
      const Observation& obs = observations[k];
      results[k] = ToInputRate(results[k], body, obs.fps, obs.num_frames());
      // At 30 Hz the clip's mask is the prepared observation's (resampling is the identity).
      results[k].mask = std::abs(obs.fps - kDefaultTargetFps) < 1e-9 && obs.num_frames() == clips[k].num_frames()
                            ? clips[k].mask
                            : PrepareObservation(obs, where[k]).mask;
    }
  });
  return results;
}

DenoiseResult RegressionDenoise(MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                                const std::string& where, const DenoiseOptions& options) {
  return std::move(RegressionDenoiseBatch(model, body, {obs}, {where}, options)[0]);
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
