// `mdvae train --train_source_balance` as a user runs it: a corpus of two source folders of
// unequal size, each given the same share of the epoch's draws.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "apps/cli_runner.h"
#include "motion/motion_sequence.h"
#include "motion/motion_test_helpers.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

TEST(TrainSourceBalanceCli, GivesEachSourceFolderTheSameShareOfTheDrawsAndTrains) {
  const std::string dir = TempDir();
  std::ofstream manifest(dir + "/manifest.csv");
  manifest << "take,source,frames,fps,split\n";
  // 70 frames at stride 2: 20 windows of 31 frames per take. Folder big/a: three training
  // takes (60 windows), small/b: one (20 windows), and one validation take.
  const char* sources[] = {"/m/big/a/t0.bvh", "/m/big/a/t1.bvh", "/m/big/a/t2.bvh", "/m/small/b/t3.bvh",
                           "/m/small/b/t4.bvh"};
  for (int i = 0; i < 5; ++i) {
    const std::string take = "t" + std::to_string(i);
    MotionSequence s = RandomSequence(70, 30.0, 0, 200 + i, 10);
    s.pose_body *= 0.2;
    WriteAmass(dir + "/" + take + ".npz", s);
    manifest << take << "," << sources[i] << ",70,30," << (i < 4 ? "train" : "val") << "\n";
  }
  manifest.close();
  const auto r = RunMdvae({"train", "--config", "tiny", "--data", dir, "--out", dir + "/run", "--stride", "2",
                           "--epochs", "1", "--progress=false", "--train_source_balance", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("source balance 1: big/a, 60 windows, 50 % of the draws"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("source balance 1: small/b, 20 windows, 50 % of the draws"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/run/checkpoint.npz"));
}

}  // namespace
}  // namespace mdvae::testing
