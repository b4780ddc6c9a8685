// `mdvae sample` as a user runs it: the shipped prior rolled out from a sequence's first frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "apps/cli_runner.h"
#include "io/npz.h"
#include "motion/motion_sequence.h"
#include "motion/motion_test_helpers.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

namespace fs = std::filesystem;

TEST(SampleCli, WritesTheFramesAskedForAndReportsTheFloorDistanceOfTheKeptDraws) {
  const std::string dir = TempDir();
  MotionSequence s = RandomSequence(5, 30.0, 0, 21, 10);
  s.pose_body *= 0.2;
  WriteAmass(dir + "/x0.npz", s);
  const auto r = RunMdvae({"sample", "--model", "data/models/prior-cpu", "--x0", dir + "/x0.npz", "-o",
                           dir + "/out.npz", "--frames", "70", "--sample_candidates", "4", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Npz out = ReadNpz(dir + "/out.npz");
  EXPECT_EQ(out.Get("joints").shape, (std::vector<int64_t>{70, 22, 3}));
  EXPECT_EQ(out.Get("trans").shape, (std::vector<int64_t>{70, 3}));
  // 69 drawn frames are three windows of 30 (the last one part); the kept draws are no farther
  // from the floor than a single draw is on average.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("mean of 3 window\\(s\\): ([0-9.]+) m kept, ([0-9.]+) m a single "
                                                     "draw's \\(4 draw\\(s\\) per window\\)")))
      << r.out;
  EXPECT_LE(std::stod(m[1]), std::stod(m[2]));
  // One row per second of the 70 frames: 0, 1 and 2 s.
  EXPECT_NE(r.out.find("| 2.0 |"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("| 3.0 |"), std::string::npos) << r.out;
  EXPECT_EQ(TemporaryFilesIn(dir), 0);
}

}  // namespace
}  // namespace mdvae::testing
