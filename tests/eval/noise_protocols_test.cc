// Noise protocols: their statistics, rates, determinism and the observation schema.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "eval/noise_protocols.h"
#include "eval/position_error.h"
#include "eval_test_helpers.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

TEST(NoiseProtocol, NamesRoundTripAndUnknownIsOneLine) {
  for (const char* name : {"joints-gaussian", "pose-params", "estimator"}) {
    EXPECT_EQ(NoiseProtocolName(ParseNoiseProtocol(name)), name);
  }
  EXPECT_EQ(ErrorOf([] { ParseNoiseProtocol("blur"); }),
            "--protocol: unknown protocol 'blur' (joints-gaussian, pose-params, estimator)");
}

TEST(NoiseProtocol, BadOptionNamesItsFlag) {
  NoiseOptions o;
  o.jitter_rho = 1.0;
  EXPECT_EQ(ErrorOf([&] { ValidateNoiseOptions(o); }), "--corrupt_jitter_rho: must be in [0, 1), got 1");
}

TEST(JointsGaussian, StdIsFourCentimetresAndNothingIsDropped) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(300, 30.0);
  const NoisyObservation obs = CorruptSequence(seq, body, NoiseProtocol::kJointsGaussian, {}, 7);
  const torch::Tensor d = obs.joints - obs.gt_joints;  // 300*22*3 = 19800 samples
  EXPECT_NEAR(d.std().item<double>(), 0.04, 0.05 * 0.04);
  EXPECT_NEAR(d.mean().item<double>(), 0.0, 0.002);
  EXPECT_EQ(obs.mask.sum().item<int64_t>(), 300 * 22);
  EXPECT_FALSE(obs.noisy.defined());
  // The ground truth is the body model's joints 0..21 of the clean parameters.
  EXPECT_TRUE(torch::allclose(obs.gt_joints, PosedJoints(ParamsFromSequence(seq), body)));
}

TEST(PoseParams, HitsTheTargetMeanJointError) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(120, 30.0);
  for (double target : {0.129, 0.05}) {
    NoiseOptions o;
    o.pose_target_error = target;
    const NoisyObservation obs = CorruptSequence(seq, body, NoiseProtocol::kPoseParams, o, 3);
    EXPECT_NEAR(MeanPointError(obs.joints, obs.gt_joints), target, 0.02 * target);
    ASSERT_TRUE(obs.noisy.defined());
    EXPECT_GT(obs.pose_sigma, 0.0);
    // The observed joints are M_beta of the noisy parameters.
    EXPECT_TRUE(torch::allclose(obs.joints, PosedJoints(obs.noisy, body), 1e-9, 1e-9));
    // Noise on the root + body pose only: hands untouched; trans noise scaled by the ratio.
    EXPECT_TRUE(torch::equal(obs.noisy.poses.narrow(1, 66, 6), obs.gt.poses.narrow(1, 66, 6)));
    const double trans_std = (obs.noisy.trans - obs.gt.trans).std().item<double>();
    EXPECT_NEAR(trans_std, 0.1 * obs.pose_sigma, 0.25 * 0.1 * obs.pose_sigma);
  }
}

TEST(Estimator, DropsSpikesAndJitterAtTheStatedRates) {
  const BodyModel body = testing::EvalBody();
  const int64_t n = 2000;
  const MotionSequence seq = testing::WavySequence(n, 30.0);
  const NoiseOptions o;
  const NoisyObservation obs = CorruptSequence(seq, body, NoiseProtocol::kEstimator, o, 11);
  const torch::Tensor observed = obs.mask.to(torch::kBool);
  // Dropped frames: exactly 5% of the frames, in runs of >= drop_run_min frames.
  const torch::Tensor frame_dropped = ~observed.any(1);
  EXPECT_EQ(frame_dropped.sum().item<int64_t>(), 100);
  // Runs are only cut short by the clip's end or by reaching the exact total.
  int64_t run = 0, runs = 0, short_runs = 0;
  for (int64_t t = 0; t <= n; ++t) {
    if (t < n && frame_dropped[t].item<bool>()) {
      ++run;
    } else if (run > 0) {
      ++runs;
      short_runs += run < o.drop_run_min;
      run = 0;
    }
  }
  EXPECT_LE(short_runs, 2);
  EXPECT_LE(runs, 100 / o.drop_run_min + 2);
  // Dropped joints: 2% of the joint-frames of the kept frames.
  const torch::Tensor kept = ~frame_dropped;
  const double kept_entries = 22.0 * kept.sum().item<double>();
  const double joint_drop = 1.0 - observed.sum().item<double>() / kept_entries;
  EXPECT_NEAR(joint_drop, 0.02, 0.15 * 0.02);
  // Missing entries are NaN, observed ones finite.
  EXPECT_TRUE(torch::equal(torch::isfinite(obs.joints).all(-1), observed));
  // Spikes: 1% of observed joint-frames, displaced 20-50 cm (+ a few cm of jitter).
  const torch::Tensor spiked = obs.outliers.to(torch::kBool);
  EXPECT_NEAR(spiked.sum().item<double>() / observed.sum().item<double>(), 0.01, 0.15 * 0.01);
  const torch::Tensor dist = (obs.joints - obs.gt_joints).norm(2, -1);
  const torch::Tensor spike_dist = dist.masked_select(spiked);
  EXPECT_GT(spike_dist.min().item<double>(), 0.2 - 0.15);
  EXPECT_NEAR(spike_dist.mean().item<double>(), 0.35, 0.03);
  // Jitter elsewhere: per-coordinate std 3 cm and lag-1 correlation 0.9 (all joints observed
  // at t and t+1, no spike at either).
  const torch::Tensor e = obs.joints - obs.gt_joints;
  const torch::Tensor clean = observed & ~spiked;
  const torch::Tensor pair = (clean.narrow(0, 0, n - 1) & clean.narrow(0, 1, n - 1)).unsqueeze(-1).expand({n - 1, 22, 3});
  const torch::Tensor e0 = e.narrow(0, 0, n - 1).masked_select(pair), e1 = e.narrow(0, 1, n - 1).masked_select(pair);
  EXPECT_NEAR(e0.std().item<double>(), 0.03, 0.1 * 0.03);
  const double corr = ((e0 * e1).mean() / (e0.std() * e1.std())).item<double>();
  EXPECT_NEAR(corr, 0.9, 0.03);
}

TEST(NoiseProtocol, DeterministicPerSeed) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(60, 30.0);
  for (NoiseProtocol p : {NoiseProtocol::kJointsGaussian, NoiseProtocol::kPoseParams, NoiseProtocol::kEstimator}) {
    const NoisyObservation a = CorruptSequence(seq, body, p, {}, 5);
    const NoisyObservation b = CorruptSequence(seq, body, p, {}, 5);
    const NoisyObservation c = CorruptSequence(seq, body, p, {}, 6);
    EXPECT_TRUE(torch::equal(a.mask, b.mask));
    EXPECT_TRUE(torch::allclose(a.joints, b.joints, 0, 0, /*equal_nan=*/true)) << NoiseProtocolName(p);
    EXPECT_FALSE(torch::allclose(a.joints, c.joints, 1e-6, 1e-6, /*equal_nan=*/true)) << NoiseProtocolName(p);
  }
}

TEST(Observation, SchemaRoundTripsThroughNpz) {
  const BodyModel body = testing::EvalBody();
  const MotionSequence seq = testing::WavySequence(40, 30.0);
  const NoisyObservation obs = CorruptSequence(seq, body, NoiseProtocol::kPoseParams, {}, 9);
  const std::string path = testing::TempDir() + "/obs.npz";
  WriteNpz(path, ObservationNpz(obs));
  const Npz npz = ReadNpz(path);
  EXPECT_EQ(npz.Get("joints").shape, (std::vector<int64_t>{40, 22, 3}));
  EXPECT_EQ(npz.Get("joints").dtype, DType::kFloat64);
  EXPECT_EQ(npz.Get("mask").dtype, DType::kUInt8);
  EXPECT_EQ(npz.Get("mask").shape, (std::vector<int64_t>{40, 22}));
  EXPECT_TRUE(npz.Get("fps").shape.empty());
  EXPECT_DOUBLE_EQ(npz.Get("fps").ScalarAsDouble("fps"), 30.0);
  EXPECT_EQ(npz.Get("protocol").dtype, DType::kUnicode);
  EXPECT_EQ(npz.Get("protocol").text, "pose-params");
  EXPECT_EQ(npz.Get("seed").dtype, DType::kInt64);
  EXPECT_TRUE(npz.Get("seed").shape.empty());
  EXPECT_EQ(npz.Get("gt_poses").shape, (std::vector<int64_t>{40, 72}));
  EXPECT_EQ(npz.Get("gt_trans").shape, (std::vector<int64_t>{40, 3}));
  EXPECT_EQ(npz.Get("gt_betas").shape, (std::vector<int64_t>{2}));
  EXPECT_EQ(npz.Get("poses").shape, (std::vector<int64_t>{40, 72}));
  EXPECT_TRUE(torch::equal(npz.Tensor("gt_joints"), obs.gt_joints));
  const NoisyObservation g = CorruptSequence(seq, body, NoiseProtocol::kJointsGaussian, {}, 9);
  EXPECT_FALSE(ObservationNpz(g).Has("poses"));
}

}  // namespace
}  // namespace mdvae
