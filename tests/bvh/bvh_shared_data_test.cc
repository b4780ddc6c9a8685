// Every BVH take under ../shared/data parses and runs through FK; the two
// rigs there (Bandai, CMU) have the layouts their README promises.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_skeleton_guess.h"
#include "test_support.h"

namespace mdvae {
namespace {
namespace fs = std::filesystem;

std::vector<std::string> BvhFilesUnder(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

bool IsBandai(const std::string& path) { return path.find("/bandai/") != std::string::npos; }

TEST(BvhSharedDataTest, EveryTakeParsesWithFiniteForwardKinematics) {
  MDVAE_REQUIRE_SHARED_DATA(data);
  const std::vector<std::string> files = BvhFilesUnder(data);
  ASSERT_GE(files.size(), 1168u);
  int bandai = 0, cmu = 0;
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const BvhClip clip = ReadBvh(path);
    ASSERT_GT(clip.num_frames(), 0);
    for (const Eigen::Matrix3Xd& p : BvhForwardKinematics(clip)) {
      ASSERT_TRUE(p.allFinite());
      ASSERT_EQ(p.cols(), clip.num_joints());
    }
    int joints = 0;
    for (const BvhJoint& j : clip.joints) joints += j.end_site ? 0 : 1;
    if (IsBandai(path)) {
      ++bandai;
      ASSERT_EQ(joints, 22);
      ASSERT_EQ(clip.num_joints(), 22 + 5);  // head, two hands, two toes end sites
      for (const BvhJoint& j : clip.joints) ASSERT_EQ(j.channels.size(), j.end_site ? 0u : 6u);
      ASSERT_EQ(clip.nominal_fps(), 30.0);
      ASSERT_EQ(clip.joints[0].name, "joint_Root");
    } else {
      ++cmu;
      ASSERT_EQ(clip.nominal_fps(), 120.0);
      ASSERT_EQ(clip.joints[0].channels.size(), 6u);
      const std::vector<BvhChannel> zyx{BvhChannel::kZrotation, BvhChannel::kYrotation,
                                        BvhChannel::kXrotation};
      for (int j = 1; j < clip.num_joints(); ++j) {
        if (clip.joints[j].end_site) continue;
        ASSERT_EQ(clip.joints[j].channels.size(), 3u) << clip.joints[j].name;
        ASSERT_TRUE(std::all_of(clip.joints[j].channels.begin(), clip.joints[j].channels.end(),
                                [](BvhChannel c) { return !IsPositionChannel(c); }));
      }
      ASSERT_EQ(clip.joints[1].channels, zyx);
    }
  }
  EXPECT_EQ(bandai, 1165);
  EXPECT_EQ(cmu, 3);
}

TEST(BvhSharedDataTest, GuessesUnitsAndUpAxisOfBothRigs) {
  MDVAE_REQUIRE_SHARED_DATA(data);
  const BvhClip bandai = ReadBvh(
      data + "/bandai/dataset/Bandai-Namco-Research-Motiondataset-1/data/dataset-1_walk_normal_002.bvh");
  const BvhUpAxisGuess bandai_up = GuessBvhUpAxis(bandai);
  EXPECT_EQ(bandai_up.axis, 1);
  EXPECT_EQ(bandai_up.sign, 1);
  const BvhUnitGuess bandai_unit = GuessBvhUnit(bandai);
  EXPECT_EQ(bandai_unit.unit, BvhUnit::kCentimetres) << "height " << bandai_unit.height;
  const BvhClip cmu = ReadBvh(data + "/cmu/131_01.bvh");
  const BvhUpAxisGuess cmu_up = GuessBvhUpAxis(cmu);
  EXPECT_EQ(cmu_up.axis, 1);
  EXPECT_EQ(cmu_up.sign, 1);
  const BvhUnitGuess cmu_unit = GuessBvhUnit(cmu);
  EXPECT_EQ(cmu_unit.unit, BvhUnit::kCmuUnits) << "height " << cmu_unit.height;
}

}  // namespace
}  // namespace mdvae
