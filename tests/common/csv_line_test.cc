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

}  // namespace
}  // namespace mdvae
