// `mdvae denoise --mode optimize|finetune-clip`: bad flags give one error line before any model
// is read; on a denoiser folder (best.npz as `mdvae finetune` writes it) both modes write the
// regression-format .npz plus OUT.summary.json.
#include <gtest/gtest.h>

#include <filesystem>

#include "apps/cli_runner.h"
#include "common/atomic_file.h"
#include "denoise/denoise_test_util.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

TEST(DenoiseModesCli, BadFlagsGiveOneLine) {
  const std::string dir = TempDir();
  const std::vector<std::string> base = {"denoise", "--model", dir + "/no_model", dir + "/in.npz", "-o",
                                         dir + "/out.npz"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return RunMdvae(a);
  };
  ExpectOneErrorLine(with({"--mode", "bogus"}), {"--mode: unknown mode 'bogus' (available: regression, optimize, finetune-clip)"});
  ExpectOneErrorLine(with({"--mode", "optimize", "--opt_line_search", "newton"}), {"--opt_line_search: unknown line search direction 'newton' (lbfgs, bfgs or steepest)"});
  ExpectOneErrorLine(with({"--mode", "optimize", "--opt_warm_start", "zero"}), {"--opt_warm_start: unknown warm start 'zero' (regression or prior)"});
  ExpectOneErrorLine(with({"--mode", "optimize", "--opt_lbfgs_memory", "0"}), {"--opt_lbfgs_memory: must be >= 1, got 0"});
  ExpectOneErrorLine(with({"--mode", "optimize", "--opt_iterations", "-1"}), {"--opt_iterations: must be >= 0, got -1"});
  ExpectOneErrorLine(with({"--mode", "optimize", "--opt_time_budget", "-2"}), {"--opt_time_budget: must be >= 0 seconds, got -2"});
  ExpectOneErrorLine(with({"--mode", "finetune-clip", "--finetune_clip_iterations", "-3"}), {"--finetune_clip_iterations: must be >= 0, got -3"});
  ExpectOneErrorLine(with({"--network_threads", "0"}), {"--network_threads: must be >= 1, got 0"});
  ExpectOneErrorLine(with({"--segment_seconds", "-5"}), {"--segment_seconds: must be >= 0, got -5"});
  ExpectOneErrorLine(with({"--segment_seconds", "10", "--segment_margin_seconds", "11"}),
                     {"--segment_margin_seconds: must be in [0, --segment_seconds], got 11"});
  EXPECT_FALSE(fs::exists(dir + "/out.npz"));
}

// A denoiser folder (best.npz as `mdvae finetune` writes it) at dir/model, a tiny model.
void WriteTinyModelFolder(const std::string& dir) { denoise_test::WriteTinyDenoiserFolder(dir + "/model"); }

BodyModel ShippedBody() { return BodyModel::Load(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz"); }

TEST(DenoiseModesCli, OptimizeAndFinetuneClipWriteResultAndSummary) {
  const std::string dir = TempDir();
  WriteTinyModelFolder(dir);
  const BodyModel body = ShippedBody();
  Observation obs = denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(25), body, 0.01);
  obs.mask[5][3] = false;  // one missing joint
  WriteObservation(dir + "/in.npz", obs);
  for (const std::string mode : {"optimize", "finetune-clip"}) {
    const std::string out = dir + "/" + mode + ".npz";
    const auto r = RunMdvae({"denoise", "--model", dir + "/model", "--mode", mode, "--opt_iterations", "3",
                             "--finetune_clip_iterations", "2", "--denoise_stride", "3", dir + "/in.npz", "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Npz npz = ReadNpz(out);
    EXPECT_EQ(npz.Tensor("joints").sizes(), (std::vector<int64_t>{25, 22, 3}));
    EXPECT_TRUE(torch::isfinite(npz.Tensor("joints")).all().item<bool>());
    EXPECT_EQ(npz.Tensor("poses").size(0), 25);
    EXPECT_EQ(npz.Tensor("mask")[5][3].item<int>(), 0);
    EXPECT_GT(npz.Tensor("runtime_s").item<double>(), 0.0);  // the clip's timed wall seconds
    const std::string summary = ReadFileToString(out + ".summary.json");
    EXPECT_NE(summary.find("\"mode\": \"" + mode + "\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"iterations\""), std::string::npos) << summary;
  }
}

// A clip longer than --segment_seconds is denoised in segments: one summary line per segment,
// every frame written, and the joints of the whole clip's run (the shape given, so that the
// segments do not fit it to the first one's frames alone).
TEST(DenoiseModesCli, ALongClipIsDenoisedInSegments) {
  const std::string dir = TempDir();
  WriteTinyModelFolder(dir);
  const BodyModel body = ShippedBody();
  Observation obs = denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(150), body, 0.02);
  obs.betas = torch::zeros({10}, torch::kFloat64);
  WriteObservation(dir + "/in.npz", obs);
  std::vector<torch::Tensor> joints;
  for (const std::string seconds : {"0", "2"}) {
    const std::string out = dir + "/out" + seconds + ".npz";
    const auto r = RunMdvae({"denoise", "--model", dir + "/model", "--mode", "optimize", "--opt_iterations", "0",
                             "--segment_seconds", seconds, "--segment_margin_seconds", "0.5", "--denoise_stride", "3",
                             dir + "/in.npz", "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    joints.push_back(ReadNpz(out).Tensor("joints"));
    const std::string summary = ReadFileToString(out + ".summary.json");
    // 150 frames in cores of 60: [0, 60), [60, 120), [120, 150).
    EXPECT_EQ(r.out.find("segment 3/3: latent fit: ") != std::string::npos, seconds == "2") << r.out;
    EXPECT_EQ(summary.find("\"segments\"") != std::string::npos, seconds == "2") << summary;
  }
  ASSERT_EQ(joints[1].size(0), 150);
  EXPECT_LT((joints[0] - joints[1]).abs().max().item<double>(), 1e-5);
}

// One file's forward passes split over a thread team give the one-thread result.
TEST(DenoiseModesCli, RegressionSplitOverNetworkThreadsMatchesOneThread) {
  const std::string dir = TempDir();
  WriteTinyModelFolder(dir);
  const BodyModel body = ShippedBody();
  WriteObservation(dir + "/in.npz", denoise_test::NoisyJointObservation(denoise_test::SyntheticMotion(40), body, 0.02));
  std::vector<torch::Tensor> joints;
  for (const std::string threads : {"1", "2"}) {
    const std::string out = dir + "/out" + threads + ".npz";
    const auto r = RunMdvae({"denoise", "--model", dir + "/model", "--network_threads", threads, "--denoise_stride",
                             "3", dir + "/in.npz", "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    joints.push_back(ReadNpz(out).Tensor("joints"));
  }
  EXPECT_LT((joints[0] - joints[1]).abs().max().item<double>(), 1e-5);
  EXPECT_GT(joints[0].abs().max().item<double>(), 0.1);  // a real motion, not zeros
}

}  // namespace
}  // namespace mdvae::testing
