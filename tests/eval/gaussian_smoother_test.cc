#include "eval/gaussian_smoother.h"

#include <gtest/gtest.h>

#include <cmath>

#include "motion/gap_fill.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

torch::Tensor F64(std::vector<double> v, std::vector<int64_t> shape) {
  return torch::tensor(v, torch::kFloat64).reshape(shape);
}

TEST(GaussianSmoother, ImpulseGivesTheNormalisedGaussianWeights) {
  // One joint, x coordinate 1 at frame 5 of 11; sigma 1, truncate 2 -> radius 2.
  auto j = torch::zeros({11, 1, 3}, torch::kFloat64);
  j[5][0][0] = 1.0;
  const auto s = GaussianSmoothJoints(j, {}, {1.0, 2.0});
  const double w0 = 1, w1 = std::exp(-0.5), w2 = std::exp(-2.0), norm = w0 + 2 * w1 + 2 * w2;
  EXPECT_NEAR(s[5][0][0].item<double>(), w0 / norm, 1e-12);
  EXPECT_NEAR(s[4][0][0].item<double>(), w1 / norm, 1e-12);
  EXPECT_NEAR(s[7][0][0].item<double>(), w2 / norm, 1e-12);
  EXPECT_NEAR(s[8][0][0].item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(s[5][0][1].item<double>(), 0.0, 1e-12);
}

TEST(GaussianSmoother, ConstantsStayAndInteriorRampsArePreserved) {
  auto t = torch::arange(20, torch::kFloat64);
  auto j = torch::stack({t * 0.1, torch::full_like(t, 2.0), -t}, -1).unsqueeze(1);  // [20,1,3]
  const auto s = GaussianSmoothJoints(j, {}, {2.0, 3.0});
  EXPECT_TRUE(torch::allclose(s.select(2, 1), torch::full({20, 1}, 2.0, torch::kFloat64)));
  // Frames 6..13 see the whole symmetric kernel: a linear signal is unchanged there.
  EXPECT_TRUE(torch::allclose(s.slice(0, 6, 14), j.slice(0, 6, 14), 1e-9, 1e-12));
  // At the ends the renormalised one-sided kernel pulls towards the interior.
  EXPECT_GT(s[0][0][0].item<double>(), 0.0);
}

TEST(GaussianSmoother, MissingEntriesAreInterpolatedNotZeroed) {
  // x: 0, NaN, NaN, 3, (masked 100), 5 -> interpolation 0 1 2 3 4 5.
  auto j = F64({0, 0, 0, NAN, 0, 0, NAN, 0, 0, 3, 0, 0, 100, 0, 0, 5, 0, 0}, {6, 1, 3});
  auto observed = torch::tensor({1, 1, 1, 1, 0, 1}, torch::kBool).reshape({6, 1});
  const auto filled = InterpolateMissingJoints(j, observed);
  EXPECT_TRUE(torch::allclose(filled.select(2, 0).squeeze(1),
                              torch::arange(6, torch::kFloat64)));
  // A tiny kernel leaves the interpolation itself.
  const auto s = GaussianSmoothJoints(j, observed, {0.05, 3.0});
  EXPECT_TRUE(torch::allclose(s, filled));
  // Leading / trailing gaps hold the nearest observed value; a joint never observed stays NaN.
  const double n = NAN;
  auto three = F64({n, n, n, 1, 1, 1, n, n, n,  //
                    7, 7, 7, 2, 2, 2, n, n, n,  //
                    n, n, n, n, n, n, n, n, n},
                   {3, 3, 3});
  const auto f3 = InterpolateMissingJoints(three, {});
  EXPECT_DOUBLE_EQ(f3[0][0][0].item<double>(), 7.0);
  EXPECT_DOUBLE_EQ(f3[2][0][0].item<double>(), 7.0);
  EXPECT_DOUBLE_EQ(f3[0][1][0].item<double>(), 1.0);
  EXPECT_DOUBLE_EQ(f3[2][1][2].item<double>(), 2.0);
  EXPECT_TRUE(torch::isnan(f3.select(1, 2)).all().item<bool>());
}

TEST(GaussianSmoother, BadInputIsRefused) {
  EXPECT_NE(ErrorOf([] { GaussianSmoothJoints(torch::zeros({4, 2}), {}); }).find("[N,J,3]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { GaussianSmoothJoints(torch::zeros({4, 2, 3}), {}, {0.0, 3.0}); })
                .find("must be > 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              GaussianSmoothJoints(torch::zeros({4, 2, 3}), torch::ones({4, 3}, torch::kBool));
            }).find("mask must be"),
            std::string::npos);
}

}  // namespace
}  // namespace mdvae
