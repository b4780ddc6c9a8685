#include "prior/window_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"

namespace mdvae {
namespace {

TEST(WindowSampling, SourceBalanceWeighsEachWindowByItsFolderSizeToThePowerMinusB) {
  const std::vector<std::string> folders = {"a", "a", "a", "b"};
  EXPECT_EQ(SourceBalanceWeights(folders, 0.0), (std::vector<double>{1, 1, 1, 1}));
  // B = 1: a's three windows share what b's one gets: raw 1/3 x 3 and 1, averaging 1 -> x2.
  const auto one = SourceBalanceWeights(folders, 1.0);
  ASSERT_EQ(one.size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(one[i], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(one[3], 2.0, 1e-12);
  // B = 1/2: raw 3^-1/2 and 1, sum sqrt(3) + 1, scaled to average 1.
  const auto half = SourceBalanceWeights(folders, 0.5);
  const double scale = 4.0 / (std::sqrt(3.0) + 1.0);
  EXPECT_NEAR(half[0], scale / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(half[3], scale, 1e-12);
}

TEST(WindowSampling, RefusesABalanceOutsideZeroToOne) {
  for (const double b : {-0.1, 1.01, std::nan("")}) {
    try {
      SourceBalanceWeights({"a"}, b);
      FAIL() << b;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--train_source_balance: must be in [0, 1]"), std::string::npos);
    }
  }
}

TEST(WindowSampling, WithoutWeightsAnEpochVisitsEveryWindowOnceInAnOrderFixedBySeedAndEpoch) {
  const auto order = EpochWindowOrder(50, {}, 7, 3);
  EXPECT_TRUE(torch::equal(std::get<0>(order.sort()), torch::arange(50, torch::kInt64)));
  EXPECT_TRUE(torch::equal(order, EpochWindowOrder(50, {}, 7, 3)));  // a resumed run
  EXPECT_FALSE(torch::equal(order, EpochWindowOrder(50, {}, 7, 4)));
}

TEST(WindowSampling, WeightedEpochsDrawWindowsInProportionToTheirWeights) {
  // 4,000 windows: the first 1,000 weigh 3, the next 2,000 weigh 1, the last 1,000 weigh 0.
  // The first thousand should get 3,000 / 5,000 of the draws and the last none.
  const int64_t W = 4000;
  std::vector<double> w(W, 1.0);
  for (int64_t i = 0; i < 1000; ++i) w[i] = 3.0;
  for (int64_t i = 3000; i < W; ++i) w[i] = 0.0;
  const auto order = EpochWindowOrder(W, w, 1, 0);
  ASSERT_EQ(order.numel(), W);
  const double heavy = (order < 1000).sum().item<double>() / W;
  EXPECT_NEAR(heavy, 0.6, 4 * std::sqrt(0.6 * 0.4 / W));  // four binomial standard deviations
  EXPECT_EQ((order >= 3000).sum().item<int64_t>(), 0);
  EXPECT_GE(order.min().item<int64_t>(), 0);
  EXPECT_TRUE(torch::equal(order, EpochWindowOrder(W, w, 1, 0)));
}

TEST(WindowSampling, BadWeightsAreReported) {
  const auto message = [](int64_t n, const std::vector<double>& w) {
    try {
      EpochWindowOrder(n, w, 0, 0);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(3, {1, 1}), "window weights: 2 weights for 3 windows");
  EXPECT_EQ(message(2, {0, 0}), "window weights: all weights are 0");
  EXPECT_EQ(message(2, {1, -1}), "window weights: a weight is -1");
}

}  // namespace
}  // namespace mdvae
