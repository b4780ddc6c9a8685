#include "common/csv_line.h"

#include <gtest/gtest.h>

namespace mdvae {
namespace {

TEST(SplitCsvLine, KeepsEmptyFieldsAndDropsCarriageReturns) {
  EXPECT_EQ(SplitCsvLine("a,b,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitCsvLine("a,,c"), (std::vector<std::string>{"a", "", "c"}));
  EXPECT_EQ(SplitCsvLine("a,b,"), (std::vector<std::string>{"a", "b", ""}));
  EXPECT_EQ(SplitCsvLine("a,b\r"), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(SplitCsvLine("").empty());
}

TEST(SplitFlagList, TrimsEachItemAndDropsEmptyOnes) {
  EXPECT_EQ(SplitFlagList(" a, ,b,"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(SplitFlagList("optimize:1,3,\t10 "), (std::vector<std::string>{"optimize:1", "3", "10"}));
  EXPECT_TRUE(SplitFlagList(",,").empty());
  EXPECT_TRUE(SplitFlagList("").empty());
}

}  // namespace
}  // namespace mdvae
