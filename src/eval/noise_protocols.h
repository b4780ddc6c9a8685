// Noise protocols that turn a clean AMASS sequence into an observation for the
// denoiser (what `mdvae corrupt` writes; schema in docs/evaluation.md):
//  - joints-gaussian: i.i.d. N(0, sigma^2) per coordinate on the 22 body joints
//    (HuMoR's noisy-joints experiment, sigma = 4 cm);
//  - pose-params: Gaussian noise on the axis-angle root + body pose (and
//    trans_ratio x that on trans), its scale found by bisection so that the mean
//    joint error hits a target (12.9 cm by default);
//  - estimator: what a per-frame pose estimator gives: AR(1) temporally correlated
//    jitter, outlier spikes, dropped frames (runs) and dropped joints (NaN, mask 0).
// Deterministic for a seed (LibTorch's CPU generator).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "eval/smpl_params.h"

namespace mdvae {

class BodyModel;
class Npz;
struct MotionSequence;

enum class NoiseProtocol { kJointsGaussian, kPoseParams, kEstimator };

// "joints-gaussian" | "pose-params" | "estimator"; throws
// mdvae::Error("--protocol: unknown protocol 'X' (joints-gaussian, pose-params, estimator)").
NoiseProtocol ParseNoiseProtocol(const std::string& name);
std::string NoiseProtocolName(NoiseProtocol protocol);

struct NoiseOptions {
  // joints-gaussian
  double joint_sigma = 0.04;          // metres per coordinate
  // pose-params
  double pose_target_error = 0.129;   // metres, mean joint error to reach
  double pose_trans_ratio = 0.1;      // trans sigma (m) per pose sigma (rad)
  double pose_tolerance = 0.002;      // relative tolerance of the bisection
  // estimator
  double jitter_std = 0.03;           // metres, stationary per-coordinate std
  double jitter_rho = 0.9;            // AR(1) frame-to-frame correlation
  double spike_rate = 0.01;           // fraction of joint-frames displaced
  double spike_min = 0.20, spike_max = 0.50;  // metres, uniform magnitude, random direction
  double drop_frame_rate = 0.05;      // fraction of frames missing (exact, rounded)
  int drop_run_min = 5, drop_run_max = 15;    // frames per missing run (uniform)
  double drop_joint_rate = 0.02;      // fraction of the other joint-frames missing
};

// Throws mdvae::Error("--corrupt_<flag>: ...") for an option out of range.
void ValidateNoiseOptions(const NoiseOptions& options);

struct NoisyObservation {
  std::string protocol;
  uint64_t seed = 0;
  double fps = 0.0;
  torch::Tensor joints;     // [N,22,3] float64, NaN where mask = 0
  torch::Tensor mask;       // [N,22] uint8, 1 = observed
  torch::Tensor outliers;   // [N,22] uint8, 1 = observed and spiked (estimator)
  torch::Tensor gt_joints;  // [N,22,3]
  SmplParams gt;            // the clean parameters
  SmplParams noisy;         // pose-params only: the noisy parameters (else undefined)
  double pose_sigma = 0.0;  // pose-params only: the noise scale found (radians)
};

// Corrupts `clean` (joints through `body`) with `protocol`. Throws for invalid
// options or sequences.
NoisyObservation CorruptSequence(const MotionSequence& clean, const BodyModel& body,
                                 NoiseProtocol protocol, const NoiseOptions& options, uint64_t seed);

// The observation schema: joints, mask, fps, protocol, seed, gt_joints, gt_poses,
// gt_trans, gt_betas, outlier_mask; for pose-params also poses, trans, betas.
Npz ObservationNpz(const NoisyObservation& obs);

}  // namespace mdvae
