// mdvae corrupt: turns a clean AMASS sequence into a noisy observation for the
// denoiser (protocols and schema in docs/evaluation.md), the ground truth kept beside.
#include <gflags/gflags.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <iostream>

#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "eval/noise_protocols.h"
#include "eval/position_error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "motion/resample.h"
#include "noise_flags.h"
#include "npz_inputs.h"
#include "smpl/body_model.h"

DEFINE_string(protocol, "joints-gaussian", "corrupt: joints-gaussian | pose-params | estimator");
DEFINE_double(corrupt_fps, 30.0, "corrupt: resample the clean sequence to this rate first (0: keep)");
DEFINE_double(corrupt_joint_sigma, 0.04, "corrupt joints-gaussian: noise std per coordinate (m)");
DEFINE_double(corrupt_pose_target, 0.129, "corrupt pose-params: mean joint error to reach (m)");
DEFINE_double(corrupt_pose_trans_ratio, 0.1, "corrupt pose-params: trans std (m) per pose std (rad)");
DEFINE_double(corrupt_pose_tolerance, 0.002, "corrupt pose-params: relative tolerance of the bisection");
DEFINE_double(corrupt_jitter_std, 0.03, "corrupt estimator: AR(1) jitter std per coordinate (m)");
DEFINE_double(corrupt_jitter_rho, 0.9, "corrupt estimator: AR(1) frame-to-frame correlation");
DEFINE_double(corrupt_spike_rate, 0.01, "corrupt estimator: fraction of joint-frames spiked");
DEFINE_double(corrupt_spike_min, 0.20, "corrupt estimator: smallest spike (m)");
DEFINE_double(corrupt_spike_max, 0.50, "corrupt estimator: largest spike (m)");
DEFINE_double(corrupt_drop_frame_rate, 0.05, "corrupt estimator: fraction of frames missing");
DEFINE_int32(corrupt_drop_run_min, 5, "corrupt estimator: shortest run of missing frames");
DEFINE_int32(corrupt_drop_run_max, 15, "corrupt estimator: longest run of missing frames");
DEFINE_double(corrupt_drop_joint_rate, 0.02, "corrupt estimator: fraction of joint-frames missing");

namespace mdvae {

NoiseOptions NoiseOptionsFromFlags() {
  NoiseOptions o;
  o.joint_sigma = FLAGS_corrupt_joint_sigma;
  o.pose_target_error = FLAGS_corrupt_pose_target;
  o.pose_trans_ratio = FLAGS_corrupt_pose_trans_ratio;
  o.pose_tolerance = FLAGS_corrupt_pose_tolerance;
  o.jitter_std = FLAGS_corrupt_jitter_std;
  o.jitter_rho = FLAGS_corrupt_jitter_rho;
  o.spike_rate = FLAGS_corrupt_spike_rate;
  o.spike_min = FLAGS_corrupt_spike_min;
  o.spike_max = FLAGS_corrupt_spike_max;
  o.drop_frame_rate = FLAGS_corrupt_drop_frame_rate;
  o.drop_run_min = FLAGS_corrupt_drop_run_min;
  o.drop_run_max = FLAGS_corrupt_drop_run_max;
  o.drop_joint_rate = FLAGS_corrupt_drop_joint_rate;
  ValidateNoiseOptions(o);
  return o;
}

}  // namespace mdvae

namespace mdvae::app {

// Several inputs (or a folder) write OUT/<name>.npz each; input k (in the order given,
// folders sorted by name) uses seed S + k, so one call reproduces a whole corpus.
MDVAE_COMMAND(corrupt, "corrupt", "CLEAN.npz... -o NOISY.npz|DIR [--protocol P] [--seed S]",
              "Corrupt a clean AMASS sequence into a noisy observation (ground truth kept)") {
  const std::string out = RequireOutputFlag("corrupt");
  const NpzInputs inputs = CollectNpzInputs(args, "corrupt");
  const NoiseProtocol protocol = ParseNoiseProtocol(FLAGS_protocol);
  const NoiseOptions o = NoiseOptionsFromFlags();
  if (FLAGS_corrupt_fps < 0) throw MakeError("--corrupt_fps", "must be >= 0, got ", FLAGS_corrupt_fps);
  if (FLAGS_seed < 0) throw MakeError("--seed", "must be >= 0, got ", FLAGS_seed);

  const BodyModel body = BodyModel::Load(BodyPathFromFlags(), torch::kFloat64);
  torch::NoGradGuard no_grad;
  // Every input is corrupted before anything is written: a bad input leaves no output.
  std::vector<std::pair<std::string, Npz>> results;
  std::ostringstream log;
  for (size_t k = 0; k < inputs.files.size(); ++k) {
    const std::string& in_path = inputs.files[k];
    const std::string out_path = inputs.OutputFor(in_path, out);
    MotionSequence seq = ReadAmass(in_path);
    if (FLAGS_corrupt_fps > 0 && std::abs(seq.fps - FLAGS_corrupt_fps) > 1e-6) {
      seq = ResampleSequence(seq, FLAGS_corrupt_fps);
    }
    const uint64_t seed = static_cast<uint64_t>(FLAGS_seed) + k;
    const NoisyObservation obs = CorruptSequence(seq, body, protocol, o, seed);
    results.emplace_back(out_path, ObservationNpz(obs));
    const int64_t n = obs.mask.size(0);
    log << "corrupt: " << obs.protocol << " seed " << obs.seed << ", " << n << " frames at " << obs.fps
        << " Hz, " << obs.mask.sum().item<int64_t>() << "/" << n * obs.mask.size(1)
        << " joint-frames observed, MPJPE " << MpjpeMm(obs.joints, obs.gt_joints) << " mm";
    if (protocol == NoiseProtocol::kPoseParams) log << " (pose sigma " << obs.pose_sigma << " rad)";
    log << " -> " << out_path << "\n";
  }
  if (inputs.to_folder) CreateOutputFolder(out);
  for (const auto& [path, npz] : results) WriteNpz(path, npz);
  std::cout << log.str();
  return 0;
}

}  // namespace mdvae::app
