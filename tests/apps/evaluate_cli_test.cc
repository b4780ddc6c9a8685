// `mdvae evaluate` as a user runs it on folders: the fastest-window rows (eval/fast_windows.h).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "apps/cli_runner.h"
#include "io/npz.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

// Folder evaluation with the fastest windows: the rows appear per window and as means, and a
// bad fraction is refused before any file is read.
TEST(Cli, EvaluateScoresTheFastestWindowsOfAFolder) {
  const std::string dir = TempDir();
  fs::create_directories(dir + "/gt");
  fs::create_directories(dir + "/pred");
  for (const char* name : {"a.npz", "b.npz"}) {
    // 60 frames: still, then (a only) moving at 3 m/s; the prediction stays still.
    torch::Tensor gt = torch::zeros({60, 22, 3}, torch::kFloat64);
    if (std::string(name) == "a.npz") {
      gt.narrow(0, 30, 30).select(2, 0).copy_((torch::arange(30, torch::kFloat64) * 0.1).unsqueeze(1).expand({30, 22}));
    }
    Npz g, pr;
    g.Set("joints", gt);
    g.Set("fps", torch::tensor(30.0, torch::kFloat64));
    pr.Set("joints", torch::zeros({60, 22, 3}, torch::kFloat64));
    pr.Set("fps", torch::tensor(30.0, torch::kFloat64));
    WriteNpz(dir + "/gt/" + name, g);
    WriteNpz(dir + "/pred/" + name, pr);
  }
  const auto r = RunMdvae({"evaluate", "--gt", dir + "/gt", "--pred", dir + "/pred", "--eval_fast_fraction", "0.25",
                           "-o", dir + "/report"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream csv(dir + "/report.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  // 4 windows, the fastest one (a.npz from frame 30): 3 m/s, against a still prediction.
  EXPECT_NE(text.find("a.npz@30,fused joints (fastest 25% windows),30,"), std::string::npos) << text;
  EXPECT_EQ(text.find("b.npz@"), std::string::npos) << text;
  EXPECT_NE(text.find("mean,fused joints (fastest 25% windows),30,"), std::string::npos) << text;
  ExpectOneErrorLine(RunMdvae({"evaluate", "--gt", dir + "/gt", "--pred", dir + "/pred", "--eval_fast_fraction", "2"}),
                     {"--eval_fast_fraction: the fastest windows' fraction must be in (0, 1], got 2"});
}

}  // namespace
}  // namespace mdvae::testing
