// Bad input at the command line: a non-zero exit, one line naming the file and
// the problem, and no output file left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/cli_runner.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

const char* kTinyBvhHeader =
    "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n  JOINT Knee\n  {\n    OFFSET 0 -40 0\n    CHANNELS 3 Zrotation Xrotation "
    "Yrotation\n    End Site\n    {\n      OFFSET 0 -40 0\n    }\n  }\n}\nMOTION\n";

TEST(Cli, HelpListsCommands) {
  const auto r = RunMdvae({"help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"make-body", "bvh-info", "demo", "help"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

TEST(Cli, UnknownCommandFails) {
  const auto r = RunMdvae({"no-such-command"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'no-such-command'"), std::string::npos);
}

TEST(Cli, MissingBvhNamesTheFile) {
  ExpectOneErrorLine(RunMdvae({"bvh-info", "/nonexistent/take.bvh"}), {"/nonexistent/take.bvh", ""});
}

TEST(Cli, BvhWithZeroFramesOrNanOrZeroRate) {
  const std::string dir = TempDir();
  WriteText(dir + "/zero.bvh", std::string(kTinyBvhHeader) + "Frames: 0\nFrame Time: 0.0333\n");
  ExpectOneErrorLine(RunMdvae({"bvh-info", dir + "/zero.bvh"}), {dir + "/zero.bvh", "0 frames"});
  WriteText(dir + "/nan.bvh",
            std::string(kTinyBvhHeader) + "Frames: 1\nFrame Time: 0.0333\n0 90 0 0 nan 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"bvh-info", dir + "/nan.bvh"}), {dir + "/nan.bvh", "NaN"});
  WriteText(dir + "/rate.bvh", std::string(kTinyBvhHeader) + "Frames: 1\nFrame Time: 0\n0 90 0 0 0 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"bvh-info", dir + "/rate.bvh"}), {dir + "/rate.bvh", "Frame Time"});
  WriteText(dir + "/short.bvh", std::string(kTinyBvhHeader) + "Frames: 2\nFrame Time: 0.0333\n0 90 0 0 0 0\n");
  ExpectOneErrorLine(RunMdvae({"bvh-info", dir + "/short.bvh"}), {dir + "/short.bvh", ""});
}

TEST(Cli, MakeBodyWritesALoadableModel) {
  const std::string dir = TempDir();
  const auto r = RunMdvae({"make-body", "-o", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/neutral.npz"));
  // A second tool reads it back: the demo with this body.
  const auto demo = RunMdvae({"demo", "--body", dir + "/neutral.npz", "-o", dir + "/joints.npz"});
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  EXPECT_TRUE(fs::exists(dir + "/joints.npz"));
}

TEST(Cli, DemoRefusesATruncatedBodyAndWritesNothing) {
  const std::string dir = TempDir();
  WriteText(dir + "/body.npz", "PK\x03\x04 truncated");
  const auto r = RunMdvae({"demo", "--body", dir + "/body.npz", "-o", dir + "/joints.npz"});
  ExpectOneErrorLine(r, {dir + "/body.npz", ""});
  EXPECT_FALSE(fs::exists(dir + "/joints.npz"));
}

TEST(Cli, ReconstructNeedsAModelAndADatasetAndNamesTheMissingCheckpoint) {
  const std::string dir = TempDir();
  ExpectOneErrorLine(RunMdvae({"reconstruct", "--data", dir}), {"--model: a training run folder is required"});
  ExpectOneErrorLine(RunMdvae({"reconstruct", "--model", dir}), {"--data: a dataset folder is required"});
  ExpectOneErrorLine(RunMdvae({"reconstruct", "--model", dir, "--data", dir}),
                     {dir, "no best.npz or checkpoint.npz"});
}

TEST(Cli, SampleRefusesNoCandidatesAndWritesNothing) {
  const std::string dir = TempDir();
  const auto r = RunMdvae({"sample", "--model", dir, "--x0", dir + "/x0.npz", "-o", dir + "/out.npz",
                           "--sample_candidates", "0"});
  ExpectOneErrorLine(r, {"--sample_candidates: must be >= 1, got 0"});
  EXPECT_FALSE(fs::exists(dir + "/out.npz"));
}

TEST(Cli, TrainRefusesASourceBalanceOutsideZeroToOne) {
  const std::string dir = TempDir();
  for (const std::string balance : {"-0.5", "1.5", "nan"}) {
    ExpectOneErrorLine(
        RunMdvae({"train", "--data", dir, "--out", dir + "/run", "--train_source_balance", balance}),
        {"--train_source_balance: must be in [0, 1], got"});
    EXPECT_FALSE(fs::exists(dir + "/run")) << balance;
  }
}

TEST(Cli, TrainRefusesPlaybackSpeedsItCannotUse) {
  const std::string dir = TempDir();
  for (const auto& [speeds, line] : std::vector<std::pair<std::string, std::string>>{
           {"1,3", "--train_speeds: each must be in [0.5, 2], got 3"},
           {"1,fast", "--train_speeds: 'fast' is not a number"},
           {"0.8x", "--train_speeds: '0.8x' is not a number"},
           {",", "--train_speeds: no playback speed given"}}) {
    ExpectOneErrorLine(RunMdvae({"train", "--data", dir, "--out", dir + "/run", "--train_speeds", speeds}),
                       {line});
    EXPECT_FALSE(fs::exists(dir + "/run")) << speeds;
  }
}

}  // namespace
}  // namespace mdvae::testing
