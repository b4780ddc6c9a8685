#include "fitting/take_split.h"

#include <gtest/gtest.h>

#include <map>

namespace mdvae {
namespace {

TEST(TakeSplit, GroupsBandaiTakesByDatasetContentAndStyle) {
  EXPECT_EQ(TakeGroup("/d/Bandai-2/data/dataset-2_wave-right-hand_youthful_028.bvh"),
            "dataset-2_wave-right-hand_youthful");
  EXPECT_EQ(TakeGroup("dataset-1_bow_angry_001.bvh"), "dataset-1_bow_angry");
  EXPECT_EQ(TakeGroup("x/dataset-1_bow_angry_004.bvh"), TakeGroup("y/dataset-1_bow_angry_001.bvh"));
}

TEST(TakeSplit, GroupsOtherTakesByFolderAndStem) {
  EXPECT_EQ(TakeGroup("/data/cmu/131_02.bvh"), "cmu/131");
  EXPECT_EQ(TakeGroup("/data/cmu/131_03.bvh"), "cmu/131");
  EXPECT_EQ(TakeGroup("/a/b/walk.bvh"), "b/walk");
  EXPECT_EQ(TakeGroup("run_7.bvh"), "run");
  EXPECT_EQ(TakeGroup("/m/dataset-x_walk_01.bvh"), "m/dataset-x_walk");  // not Bandai's pattern
}

TEST(TakeSplit, Fnv1aMatchesTheReferenceValues) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(TakeSplit, SplitIsDeterministicAndRoughly80_10_10) {
  std::map<DatasetSplit, int> counts;
  for (int i = 0; i < 2000; ++i) {
    const std::string g = "group" + std::to_string(i);
    EXPECT_EQ(SplitForGroup(g), SplitForGroup(g));
    ++counts[SplitForGroup(g)];
  }
  EXPECT_NEAR(counts[DatasetSplit::kTrain], 1600, 80);
  EXPECT_NEAR(counts[DatasetSplit::kVal], 200, 50);
  EXPECT_NEAR(counts[DatasetSplit::kTest], 200, 50);
  EXPECT_EQ(SplitForGroup("dataset-1_bow_angry"),
            static_cast<DatasetSplit>(Fnv1a64("dataset-1_bow_angry") % 10 < 8 ? 0
                                      : Fnv1a64("dataset-1_bow_angry") % 10 == 8 ? 1 : 2));
  EXPECT_STREQ(DatasetSplitName(DatasetSplit::kVal), "val");
}

}  // namespace
}  // namespace mdvae
