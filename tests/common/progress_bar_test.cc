#include "common/progress_bar.h"

#include <gtest/gtest.h>

#include <sstream>

namespace mdvae {
namespace {

TEST(ProgressBarTest, RendersFieldsRateAndEta) {
  EXPECT_EQ(RenderProgressLine("epoch 1/3", 5, 10, "rec 1.00", 12.34, "win", 65),
            "epoch 1/3 [##########..........] 5/10 rec 1.00 | 12.3 win/s ETA 1:05");
  EXPECT_EQ(FormatDuration(3725), "1:02:05");
  EXPECT_EQ(FormatDuration(-1), "?");
  std::ostringstream out;
  ProgressBar off("x", 3, false, "win", &out);
  off.Update(1, 8, "a");
  off.Finish("a");
  EXPECT_EQ(out.str(), "");
}

}  // namespace
}  // namespace mdvae
