#include "eval/rollout_health.h"

#include <gtest/gtest.h>

#include "common/error.h"

namespace mdvae {
namespace {

TEST(RolloutHealth, SpeedAndFootHeightPerSecondByHand) {
  // 5 frames at 2 fps: every joint moves 0.1 m along x per frame (0.2 m/s) for the first
  // second, then stands still; the left ankle (joint 7) drops 0.05 m at frame 3.
  auto j = torch::zeros({5, 22, 3}, torch::kFloat64);
  j.select(2, 2).fill_(0.5);
  for (int64_t f = 0; f < 5; ++f) j.select(0, f).select(1, 0).fill_(0.1 * std::min<int64_t>(f, 2));
  j[3][7][2] = 0.45;
  j[4][7][2] = 0.45;
  const auto rows = RolloutHealthPerSecond(j, 2.0);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0].start_s, 0.0);
  EXPECT_NEAR(rows[0].mean_joint_speed_mps, 0.2, 1e-12);  // steps 0->1, 1->2
  EXPECT_NEAR(rows[0].lowest_foot_m, 0.0, 1e-12);         // frames 0..2
  EXPECT_DOUBLE_EQ(rows[1].start_s, 1.0);
  // steps 2->3 (ankle moves 0.05 m: one of 22 joints) and 3->4 (still).
  EXPECT_NEAR(rows[1].mean_joint_speed_mps, (0.05 * 2.0 / 22.0) / 2.0, 1e-12);
  EXPECT_NEAR(rows[1].lowest_foot_m, -0.05, 1e-12);
  const std::string table = RolloutHealthTable(rows);
  EXPECT_NE(table.find("| 1.0 | 0.002 | -0.050 |"), std::string::npos) << table;
}

TEST(RolloutHealth, RefusesBadShapesAndRates) {
  EXPECT_THROW(RolloutHealthPerSecond(torch::zeros({1, 22, 3}), 30.0), Error);
  EXPECT_THROW(RolloutHealthPerSecond(torch::zeros({4, 21, 3}), 30.0), Error);
  EXPECT_THROW(RolloutHealthPerSecond(torch::zeros({4, 22, 3}), 0.0), Error);
}

}  // namespace
}  // namespace mdvae
