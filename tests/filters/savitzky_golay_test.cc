#include "filters/savitzky_golay.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace mdvae {
namespace {

TEST(SavitzkyGolayFilter, InteriorWeightsMatchTheTabulatedFiveFrameQuadratic) {
  // Savitzky & Golay's table: window 5, order 2 -> (-3, 12, 17, 12, -3) / 35.
  const auto h = SavitzkyGolayWeights(5, 2);
  const double expected[5] = {-3, 12, 17, 12, -3};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(h[2][i], expected[i] / 35.0, 1e-12) << i;
  // Window 7, order 2: (-2, 3, 6, 7, 6, 3, -2) / 21.
  const auto h7 = SavitzkyGolayWeights(7, 3);  // order 3 has the same centre row as order 2
  const double e7[7] = {-2, 3, 6, 7, 6, 3, -2};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(h7[3][i], e7[i] / 21.0, 1e-12) << i;
}

TEST(SavitzkyGolayFilter, EndRowIsTheFittedLineEvaluatedAtTheFirstFrame) {
  // Window 3, order 1: the least-squares line through (-1, a), (0, b), (1, c) is
  // (a+b+c)/3 + (c-a)/2 u, so its value at u = -1 is (5a + 2b - c) / 6.
  const auto h = SavitzkyGolayWeights(3, 1);
  EXPECT_NEAR(h[0][0], 5.0 / 6, 1e-12);
  EXPECT_NEAR(h[0][1], 2.0 / 6, 1e-12);
  EXPECT_NEAR(h[0][2], -1.0 / 6, 1e-12);
}

TEST(SavitzkyGolayFilter, ReproducesPolynomialsOfItsOrderExactlyIncludingTheEnds) {
  for (int order : {0, 1, 2, 3}) {
    std::vector<double> x(40);
    for (int t = 0; t < 40; ++t) {
      const double u = t * 0.1;
      x[t] = 0.5;
      for (int k = 1; k <= order; ++k) x[t] += std::pow(u, k) * (k % 2 ? -0.3 : 0.7);
    }
    const auto y = SavitzkyGolaySmooth(x, {9, order});
    for (int t = 0; t < 40; ++t) EXPECT_NEAR(y[t], x[t], 1e-9) << "order " << order << " t " << t;
  }
  // A quadratic is NOT kept by an order-1 fit (so the check above can fail).
  std::vector<double> q(20);
  for (int t = 0; t < 20; ++t) q[t] = 0.01 * t * t;
  EXPECT_GT(std::abs(SavitzkyGolaySmooth(q, {9, 1})[10] - q[10]), 1e-3);
}

TEST(SavitzkyGolayFilter, ShortClipIsOnePolynomialFit) {
  const std::vector<double> x = {1.0, 3.0, 2.0};
  const auto y = SavitzkyGolaySmooth(x, {9, 1});  // a line through three points
  EXPECT_NEAR(y[0], (5 * 1.0 + 2 * 3.0 - 2.0) / 6, 1e-12);
  EXPECT_NEAR(y[1], 2.0, 1e-12);
}

TEST(SavitzkyGolayFilter, JointsFillGapsThenSmoothAndRejectBadOptions) {
  // A linear trajectory with a missing frame: the fill and an order-1 fit both keep the line.
  torch::Tensor joints = torch::zeros({12, 2, 3}, kF64);
  for (int t = 0; t < 12; ++t) joints[t] = 0.1 * t;
  torch::Tensor mask = torch::ones({12, 2}, torch::kBool);
  mask[5][0] = false;
  joints[5][0] = 99.0;  // not observed: must not be read
  const torch::Tensor y = SavitzkyGolayJoints(joints, mask, {5, 1});
  for (int t = 0; t < 12; ++t) EXPECT_NEAR(y[t][0][1].item<double>(), 0.1 * t, 1e-12) << t;
  EXPECT_NE(testing::ErrorOf([&] { SavitzkyGolayJoints(joints, mask, {4, 1}); }).find("window must be odd"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] { SavitzkyGolayJoints(joints, mask, {5, 5}); }).find("order"), std::string::npos);
}

}  // namespace
}  // namespace mdvae
