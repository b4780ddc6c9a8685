#include "filters/butterworth.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace mdvae {
namespace {

std::vector<double> Sine(int n, double f, double fps, double phase = 0.0) {
  std::vector<double> x(n);
  for (int t = 0; t < n; ++t) x[t] = std::sin(2 * M_PI * f * t / fps + phase);
  return x;
}

TEST(ButterworthFilter, MagnitudeIsMinus3dBAtTheCutoffAndOneAtDc) {
  for (int order : {1, 2, 3, 4}) {
    const auto s = ButterworthSections({order, 4.0}, 30.0);
    EXPECT_NEAR(CascadeMagnitude(s, 4.0, 30.0), 1.0 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(CascadeMagnitude(s, 0.0, 30.0), 1.0, 1e-12) << order;
    // Butterworth's maximally flat response falls monotonically; Nyquist is a zero.
    EXPECT_LT(CascadeMagnitude(s, 8.0, 30.0), CascadeMagnitude(s, 4.0, 30.0));
    EXPECT_NEAR(CascadeMagnitude(s, 15.0, 30.0), 0.0, 1e-9);
  }
  // Second order by the bilinear transform's closed form: |H|^2 = 1 / (1 + (tan(pi f/fs) / tan(pi fc/fs))^4).
  const auto s2 = ButterworthSections({2, 4.0}, 30.0);
  const double ratio = std::tan(M_PI * 2.0 / 30) / std::tan(M_PI * 4.0 / 30);
  EXPECT_NEAR(CascadeMagnitude(s2, 2.0, 30.0), 1.0 / std::sqrt(1 + std::pow(ratio, 4)), 1e-12);
}

TEST(ButterworthFilter, ZeroPhaseSquaresTheMagnitudeAtTheCutoffWithoutLag) {
  // A sine at the cutoff comes out at |H|^2 = 1/2 of its amplitude, in phase (mid-clip).
  const double fps = 30.0, fc = 3.0;
  const std::vector<double> x = Sine(600, fc, fps);
  const std::vector<double> y = ButterworthSmooth(x, fps, {2, fc});
  // Least-squares fit y = a sin + b cos over the middle: a = 1/2, b = 0 (no phase shift).
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (int t = 150; t < 450; ++t) {
    const double s = std::sin(2 * M_PI * fc * t / fps), c = std::cos(2 * M_PI * fc * t / fps);
    ss += s * s, sc += s * c, cc += c * c, ys += y[t] * s, yc += y[t] * c;
  }
  const double det = ss * cc - sc * sc;
  const double a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
  EXPECT_NEAR(a, 0.5, 1e-6);
  EXPECT_NEAR(b, 0.0, 1e-6);
  // Shifting the input by a quarter period shifts the output by exactly that (b, not a).
  const std::vector<double> xc = Sine(600, fc, fps, M_PI / 2);
  const std::vector<double> shifted = ButterworthSmooth(xc, fps, {2, fc});
  EXPECT_NEAR(shifted[300], 0.5 * xc[300], 1e-6);
}

TEST(ButterworthFilter, ConstantsAndLinesPassUnchangedThroughTheEdges) {
  std::vector<double> c(50, 1.25), line(50);
  for (int t = 0; t < 50; ++t) line[t] = -0.2 + 0.03 * t;
  for (int order : {1, 2, 4}) {
    const auto yc = ButterworthSmooth(c, 30.0, {order, 2.0});
    const auto yl = ButterworthSmooth(line, 30.0, {order, 2.0});
    for (int t = 0; t < 50; ++t) {
      EXPECT_NEAR(yc[t], 1.25, 1e-12) << order << " " << t;
      EXPECT_NEAR(yl[t], line[t], 1e-12) << order << " " << t;
    }
  }
}

TEST(ButterworthFilter, RejectsACutoffAtOrAboveNyquist) {
  const torch::Tensor j = torch::zeros({8, 22, 3}, kF64);
  EXPECT_NE(testing::ErrorOf([&] { ButterworthJoints(j, {}, 30.0, {2, 15.0}); }).find("cutoff_hz must be in"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] { ButterworthJoints(j, {}, 30.0, {0, 4.0}); }).find("order"), std::string::npos);
}

}  // namespace
}  // namespace mdvae
