#include "eval/noise_protocols.h"

#include <cmath>
#include <limits>
#include <vector>

#include "common/error.h"
#include "eval/position_error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "smpl/body_model.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

const auto kF64 = torch::TensorOptions().dtype(torch::kFloat64);

int64_t RandomInt(int64_t low, int64_t high_inclusive, at::Generator& gen) {
  return torch::randint(low, high_inclusive + 1, {1}, gen, torch::kLong).item<int64_t>();
}

// Exactly round(rate * N) frames, laid down as runs of uniform length at uniform
// starts (overlapping runs merge into longer gaps).
torch::Tensor DroppedFrames(int64_t n, const NoiseOptions& o, at::Generator& gen) {
  const int64_t target = std::llround(o.drop_frame_rate * static_cast<double>(n));
  std::vector<uint8_t> dropped(static_cast<size_t>(n), 0);
  int64_t count = 0;
  while (count < target) {
    const int64_t len = RandomInt(o.drop_run_min, o.drop_run_max, gen);
    const int64_t start = RandomInt(0, n - 1, gen);
    for (int64_t t = start; t < std::min(n, start + len) && count < target; ++t) {
      if (!dropped[t]) dropped[t] = 1, ++count;
    }
  }
  return torch::from_blob(dropped.data(), {n}, torch::kUInt8).to(torch::kBool).clone();
}

torch::Tensor Ar1Jitter(int64_t n, const NoiseOptions& o, at::Generator& gen) {
  const torch::Tensor w = torch::randn({n, kNumBodyJoints, 3}, gen, kF64) * o.jitter_std;
  torch::Tensor e = torch::empty_like(w);
  const double innovation = std::sqrt(1.0 - o.jitter_rho * o.jitter_rho);
  e[0] = w[0];  // stationary start
  for (int64_t t = 1; t < n; ++t) e[t] = o.jitter_rho * e[t - 1] + innovation * w[t];
  return e;
}

torch::Tensor Spikes(int64_t n, const NoiseOptions& o, at::Generator& gen, torch::Tensor* hit) {
  *hit = torch::rand({n, kNumBodyJoints}, gen, kF64) < o.spike_rate;
  torch::Tensor dir = torch::randn({n, kNumBodyJoints, 3}, gen, kF64);
  dir = dir / dir.norm(2, -1, true).clamp_min(1e-12);
  const torch::Tensor mag = o.spike_min + (o.spike_max - o.spike_min) *
                                              torch::rand({n, kNumBodyJoints, 1}, gen, kF64);
  return dir * mag * hit->unsqueeze(-1);
}

SmplParams PerturbedParams(const SmplParams& gt, const torch::Tensor& eps_pose,
                           const torch::Tensor& eps_trans, double sigma, double trans_ratio) {
  SmplParams p = gt;
  p.poses = gt.poses.clone();
  p.poses.narrow(1, 0, 3 * kNumBodyJoints).add_(sigma * eps_pose);
  p.trans = gt.trans + sigma * trans_ratio * eps_trans;
  return p;
}

}  // namespace

NoiseProtocol ParseNoiseProtocol(const std::string& name) {
  if (name == "joints-gaussian") return NoiseProtocol::kJointsGaussian;
  if (name == "pose-params") return NoiseProtocol::kPoseParams;
  if (name == "estimator") return NoiseProtocol::kEstimator;
  throw Error("--protocol", "unknown protocol '" + name + "' (joints-gaussian, pose-params, estimator)");
}

std::string NoiseProtocolName(NoiseProtocol protocol) {
  switch (protocol) {
    case NoiseProtocol::kJointsGaussian: return "joints-gaussian";
    case NoiseProtocol::kPoseParams: return "pose-params";
    case NoiseProtocol::kEstimator: return "estimator";
  }
  return "?";
}

void ValidateNoiseOptions(const NoiseOptions& o) {
  auto require = [](bool ok, const char* flag, const char* what, double v) {
    if (!ok) throw MakeError(flag, what, ", got ", v);
  };
  require(o.joint_sigma >= 0 && std::isfinite(o.joint_sigma), "--corrupt_joint_sigma", "must be >= 0", o.joint_sigma);
  require(o.pose_target_error > 0 && o.pose_target_error < 2, "--corrupt_pose_target", "must be in (0, 2) metres", o.pose_target_error);
  require(o.pose_trans_ratio >= 0 && o.pose_trans_ratio <= 10, "--corrupt_pose_trans_ratio", "must be in [0, 10]", o.pose_trans_ratio);
  require(o.pose_tolerance > 0 && o.pose_tolerance < 0.1, "--corrupt_pose_tolerance", "must be in (0, 0.1)", o.pose_tolerance);
  require(o.jitter_std >= 0 && std::isfinite(o.jitter_std), "--corrupt_jitter_std", "must be >= 0", o.jitter_std);
  require(o.jitter_rho >= 0 && o.jitter_rho < 1, "--corrupt_jitter_rho", "must be in [0, 1)", o.jitter_rho);
  require(o.spike_rate >= 0 && o.spike_rate <= 1, "--corrupt_spike_rate", "must be in [0, 1]", o.spike_rate);
  require(o.spike_min >= 0 && o.spike_max >= o.spike_min, "--corrupt_spike_max", "must be >= --corrupt_spike_min >= 0", o.spike_max);
  require(o.drop_frame_rate >= 0 && o.drop_frame_rate <= 0.9, "--corrupt_drop_frame_rate", "must be in [0, 0.9]", o.drop_frame_rate);
  require(o.drop_run_min >= 1 && o.drop_run_max >= o.drop_run_min, "--corrupt_drop_run_max", "must be >= --corrupt_drop_run_min >= 1", o.drop_run_max);
  require(o.drop_joint_rate >= 0 && o.drop_joint_rate <= 0.9, "--corrupt_drop_joint_rate", "must be in [0, 0.9]", o.drop_joint_rate);
}

NoisyObservation CorruptSequence(const MotionSequence& clean, const BodyModel& body,
                                 NoiseProtocol protocol, const NoiseOptions& o, uint64_t seed) {
  ValidateNoiseOptions(o);
  ValidateSequence(clean, "clean sequence");
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  NoisyObservation obs;
  obs.protocol = NoiseProtocolName(protocol);
  obs.seed = seed;
  obs.fps = clean.fps;
  obs.gt = ParamsFromSequence(clean);
  obs.gt_joints = PosedJoints(obs.gt, body);
  const int64_t n = obs.gt_joints.size(0);
  obs.mask = torch::ones({n, kNumBodyJoints}, torch::kUInt8);
  obs.outliers = torch::zeros({n, kNumBodyJoints}, torch::kUInt8);

  switch (protocol) {
    case NoiseProtocol::kJointsGaussian:
      obs.joints = obs.gt_joints + o.joint_sigma * torch::randn({n, kNumBodyJoints, 3}, gen, kF64);
      break;
    case NoiseProtocol::kPoseParams: {
      // One fixed draw, scaled: the mean joint error grows continuously with sigma,
      // so bisection on sigma reaches the target.
      const torch::Tensor eps_pose = torch::randn({n, 3 * kNumBodyJoints}, gen, kF64);
      const torch::Tensor eps_trans = torch::randn({n, 3}, gen, kF64);
      auto error_at = [&](double sigma, SmplParams* out, torch::Tensor* joints) {
        *out = PerturbedParams(obs.gt, eps_pose, eps_trans, sigma, o.pose_trans_ratio);
        *joints = PosedJoints(*out, body);
        return MeanPointError(*joints, obs.gt_joints);
      };
      SmplParams params;
      torch::Tensor joints;
      double lo = 0.0, hi = 0.05;
      while (error_at(hi, &params, &joints) < o.pose_target_error) {
        lo = hi;
        hi *= 2.0;
        if (hi > 8.0) throw Error("--corrupt_pose_target", "unreachable by pose noise for this sequence");
      }
      double sigma = hi;
      for (int iter = 0; iter < 60; ++iter) {
        sigma = 0.5 * (lo + hi);
        const double err = error_at(sigma, &params, &joints);
        if (std::abs(err - o.pose_target_error) <= o.pose_tolerance * o.pose_target_error) break;
        (err < o.pose_target_error ? lo : hi) = sigma;
      }
      obs.noisy = params;
      obs.joints = joints;
      obs.pose_sigma = sigma;
      break;
    }
    case NoiseProtocol::kEstimator: {
      const torch::Tensor jitter = Ar1Jitter(n, o, gen);
      torch::Tensor hit;
      const torch::Tensor spikes = Spikes(n, o, gen, &hit);
      const torch::Tensor frame_drop = DroppedFrames(n, o, gen);
      const torch::Tensor joint_drop = torch::rand({n, kNumBodyJoints}, gen, kF64) < o.drop_joint_rate;
      const torch::Tensor observed = ~(frame_drop.unsqueeze(1) | joint_drop);
      obs.mask = observed.to(torch::kUInt8);
      obs.outliers = (observed & hit).to(torch::kUInt8);
      obs.joints = obs.gt_joints + jitter + spikes;
      break;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  obs.joints = torch::where(obs.mask.to(torch::kBool).unsqueeze(-1), obs.joints,
                            torch::scalar_tensor(nan, kF64));
  return obs;
}

Npz ObservationNpz(const NoisyObservation& obs) {
  Npz npz;
  npz.Set("joints", obs.joints.contiguous());
  npz.Set("mask", obs.mask.contiguous());
  npz.Set("fps", torch::tensor(obs.fps, kF64));
  npz.Set("protocol", NpyArray::FromString(obs.protocol));
  npz.Set("seed", torch::tensor(static_cast<int64_t>(obs.seed), torch::kLong));
  npz.Set("gt_joints", obs.gt_joints.contiguous());
  if (obs.gt.defined()) {
    npz.Set("gt_poses", obs.gt.poses.contiguous());
    npz.Set("gt_trans", obs.gt.trans.contiguous());
    npz.Set("gt_betas", obs.gt.betas.contiguous());
  }
  if (obs.noisy.defined()) {
    npz.Set("poses", obs.noisy.poses.contiguous());
    npz.Set("trans", obs.noisy.trans.contiguous());
    npz.Set("betas", obs.noisy.betas.contiguous());
    npz.Set("pose_sigma", torch::tensor(obs.pose_sigma, kF64));
  }
  npz.Set("outlier_mask", obs.outliers.contiguous());
  return npz;
}

}  // namespace mdvae
