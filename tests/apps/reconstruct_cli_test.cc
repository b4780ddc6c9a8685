// `mdvae reconstruct` as a user runs it: the shipped prior on a small dataset of two source folders.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>

#include "apps/cli_runner.h"
#include "kernels/joint_names.h"
#include "motion/motion_sequence.h"
#include "motion/motion_test_helpers.h"
#include "test_support.h"

namespace mdvae::testing {
namespace {

// The number in column `column` (0: the first after the label) of the table row labelled `label`.
double RowValue(const std::string& out, const std::string& label, int column) {
  std::smatch m;
  const std::regex row("\\| " + label + " \\|((?: [0-9.]+ \\|)+)");
  if (!std::regex_search(out, m, row)) return -1.0;
  std::regex number("[0-9.]+");
  const std::string cells = m[1];
  auto it = std::sregex_iterator(cells.begin(), cells.end(), number);
  for (int i = 0; i < column && it != std::sregex_iterator(); ++i) ++it;
  return it == std::sregex_iterator() ? -1.0 : std::stod(it->str());
}

TEST(ReconstructCli, BreaksTheErrorsDownBySourceFolderAndJointAndThePartsAverageToTheWhole) {
  const std::string dir = TempDir();
  // Two takes from folder studio-a (61 frames: two 31-frame windows at stride 30; 40 frames:
  // one) and one from rig-b (61 frames: two).
  const struct {
    const char* take;
    const char* source;
    int64_t frames;
  } takes[] = {{"a1", "/in/x/studio-a/a1.bvh", 61}, {"a2", "/in/x/studio-a/a2.bvh", 40},
               {"b1", "/in/y/rig-b/b1.bvh", 61}};
  std::ofstream manifest(dir + "/manifest.csv");
  manifest << "take,source,frames,fps,split\n";
  uint64_t seed = 11;
  for (const auto& t : takes) {
    MotionSequence s = RandomSequence(t.frames, 30.0, 0, seed++, 10);
    s.root_orient *= 0.2;
    s.pose_body *= 0.2;
    s.trans *= 0.1;
    WriteAmass(dir + "/" + t.take + ".npz", s);
    manifest << t.take << "," << t.source << "," << t.frames << ",30,val\n";
  }
  manifest.close();
  const auto r = RunMdvae({"reconstruct", "--model", "data/models/prior-cpu", "--data", dir, "--reconstruct_joints"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| source folder | windows | joint slots (mm) | frame 1 (mm) |"), std::string::npos) << r.out;
  ASSERT_EQ(RowValue(r.out, "x/studio-a", 0), 3.0) << r.out;
  ASSERT_EQ(RowValue(r.out, "y/rig-b", 0), 2.0) << r.out;
  // The per-window means of the folders, weighted by their windows, give the overall mean.
  for (const auto& [label, column] : {std::pair<std::string, int>{"joint slots, posterior mean \\(mm\\)", 1},
                                     {"joint slots, frame 1 \\(mm\\)", 2}}) {
    const double all = RowValue(r.out, label, 0);
    const double a = RowValue(r.out, "x/studio-a", column), b = RowValue(r.out, "y/rig-b", column);
    ASSERT_GT(all, 0.0) << label << "\n" << r.out;
    EXPECT_NEAR(all, (3.0 * a + 2.0 * b) / 5.0, 0.01) << label << "\n" << r.out;
  }
  // The 22 joints' errors average to the whole (each is a mean over the same frames), and each
  // row's folders average to its "all" column.
  EXPECT_NE(r.out.find("| joint slot error (mm) | all | x/studio-a | y/rig-b |"), std::string::npos) << r.out;
  double sum = 0.0;
  // The 22 body joints of the state: SMPL's 24 without the hands.
  for (int j = 0; j < 22; ++j) {
    const std::string& joint = SmplJointNames()[j];
    const double all = RowValue(r.out, joint, 0);
    ASSERT_GE(all, 0.0) << joint << "\n" << r.out;
    EXPECT_NEAR(all, (3.0 * RowValue(r.out, joint, 1) + 2.0 * RowValue(r.out, joint, 2)) / 5.0, 0.01) << joint;
    sum += all;
  }
  EXPECT_NEAR(sum / 22.0, RowValue(r.out, "joint slots, posterior mean \\(mm\\)", 0), 0.01) << r.out;
}

}  // namespace
}  // namespace mdvae::testing
