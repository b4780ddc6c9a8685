#include "fitting/take_split.h"

#include <gtest/gtest.h>

#include <map>

#include "common/error.h"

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

TEST(TakeSplit, LabelsATakeByTheLastTwoNamesOfItsFolder) {
  EXPECT_EQ(TakeFolderLabel("/d/cmu-daz/atelier/05_01.bvh"), "cmu-daz/atelier");
  EXPECT_EQ(TakeFolderLabel("rel/bandai/data/dataset-1_bow_angry_001.bvh"), "bandai/data");
  EXPECT_EQ(TakeFolderLabel("/data/x.bvh"), "data");
  EXPECT_EQ(TakeFolderLabel("data/x.bvh"), "data");
  EXPECT_EQ(TakeFolderLabel("x.bvh"), ".");
  EXPECT_EQ(TakeFolderLabel("/x.bvh"), ".");
  EXPECT_EQ(TakeFolderLabel(""), ".");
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

namespace mdvae {
namespace {

std::vector<std::string> TakesOfGroups(int groups) {
  std::vector<std::string> paths;
  for (int g = 0; g < groups; ++g) {
    for (int take = 1; take <= 2; ++take) paths.push_back("/d/src/s0" + std::to_string(g) + "_0" + std::to_string(take) + ".bvh");
  }
  return paths;
}

TEST(TakeSplit, AFolderWithEnoughGroupsGetsAWholeGroupInValAndInTest) {
  // Groups src/s00..src/s04 all hash to train (FNV-1a mod 10: 1, 0, 3, 2, 5); by FNV-1a
  // itself src/s01 is the smallest, src/s00 the next.
  for (int g = 0; g < 5; ++g) ASSERT_EQ(SplitForGroup("src/s0" + std::to_string(g)), DatasetSplit::kTrain);
  const auto paths = TakesOfGroups(5);
  const auto splits = AssignTakeSplits(paths, std::vector<bool>(paths.size(), false));
  ASSERT_EQ(splits.size(), 10u);
  for (size_t i = 0; i < paths.size(); ++i) {
    const int g = static_cast<int>(i / 2);
    const DatasetSplit want = g == 1 ? DatasetSplit::kTest : g == 0 ? DatasetSplit::kVal : DatasetSplit::kTrain;
    EXPECT_EQ(splits[i], want) << paths[i];
  }
  // Four groups are below the threshold: the hash alone decides.
  const auto few = TakesOfGroups(4);
  for (DatasetSplit s : AssignTakeSplits(few, std::vector<bool>(few.size(), false))) EXPECT_EQ(s, DatasetSplit::kTrain);
}

TEST(TakeSplit, ForcedTestTakesStayInTestAndMismatchedFlagsAreRefused) {
  const auto paths = TakesOfGroups(5);
  std::vector<bool> forced(paths.size(), false);
  forced[9] = true;  // one take of src/s04
  const auto splits = AssignTakeSplits(paths, forced);
  EXPECT_EQ(splits[9], DatasetSplit::kTest);
  EXPECT_EQ(splits[8], DatasetSplit::kTrain);  // its group-mate keeps the group's split
  EXPECT_THROW(AssignTakeSplits(paths, std::vector<bool>(3, false)), Error);
}

}  // namespace
}  // namespace mdvae
