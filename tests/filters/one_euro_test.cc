#include "filters/one_euro.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace mdvae {
namespace {

double Alpha(double cutoff, double dt) { return 1.0 / (1.0 + 1.0 / (2 * M_PI * cutoff * dt)); }

TEST(OneEuroFilter, ConstantPassesUnchanged) {
  const std::vector<double> x(20, 0.7);
  const auto y = OneEuroFilterTrack(x, std::vector<bool>(20, true), 30.0, {1.0, 0.5, 1.0});
  for (double v : y) EXPECT_DOUBLE_EQ(v, 0.7);
}

TEST(OneEuroFilter, RampFollowsTheHandComputedRecurrence) {
  // x_t = 0.1 t at 10 Hz, min cutoff 1 Hz, beta 2, d cutoff 1 Hz; three steps by hand.
  const double dt = 0.1;
  const std::vector<double> x = {0.0, 0.1, 0.2, 0.3};
  const auto y = OneEuroFilterTrack(x, std::vector<bool>(4, true), 10.0, {1.0, 2.0, 1.0});
  const double ad = Alpha(1.0, dt);  // 0.3858...
  double xh = 0.0, dxh = 0.0;
  EXPECT_DOUBLE_EQ(y[0], 0.0);
  for (int t = 1; t < 4; ++t) {
    const double dx = (x[t] - xh) / dt;
    dxh = dxh + ad * (dx - dxh);
    xh = xh + Alpha(1.0 + 2.0 * std::abs(dxh), dt) * (x[t] - xh);
    EXPECT_NEAR(y[t], xh, 1e-15) << t;
  }
  // Step 1 in numbers: dx = 1, dxhat = 0.38586, cutoff = 1.77173 Hz, alpha = 0.52679.
  EXPECT_NEAR(y[1], 0.1 * (1.0 / (1.0 + 1.0 / (2 * M_PI * (1.0 + 2.0 * Alpha(1.0, dt)) * dt))), 1e-15);
  EXPECT_NEAR(y[1], 0.052679, 1e-6);
  // beta = 0 is plain exponential smoothing: the ramp's lag tends to slope (1 - a) / a.
  std::vector<double> ramp(200);
  for (int t = 0; t < 200; ++t) ramp[t] = 0.01 * t;
  const auto e = OneEuroFilterTrack(ramp, std::vector<bool>(200, true), 30.0, {2.0, 0.0, 1.0});
  const double a = Alpha(2.0, 1.0 / 30);
  EXPECT_NEAR(ramp[199] - e[199], 0.01 * (1 - a) / a, 1e-9);
}

TEST(OneEuroFilter, IsCausalAndHoldsThroughGaps) {
  std::vector<double> x(30);
  for (int t = 0; t < 30; ++t) x[t] = std::sin(0.3 * t);
  std::vector<bool> seen(30, true);
  const auto y = OneEuroFilterTrack(x, seen, 30.0, {1.0, 0.1, 1.0});
  std::vector<double> changed = x;
  for (int t = 15; t < 30; ++t) changed[t] += 5.0;
  const auto z = OneEuroFilterTrack(changed, seen, 30.0, {1.0, 0.1, 1.0});
  for (int t = 0; t < 15; ++t) EXPECT_DOUBLE_EQ(y[t], z[t]) << t;  // the future does not matter
  EXPECT_NE(y[15], z[15]);
  // A gap of frames 10..12: the estimate holds, then one step of dt = 4 frames.
  seen[10] = seen[11] = seen[12] = false;
  std::vector<double> g = x;
  g[10] = g[11] = g[12] = NAN;
  const auto h = OneEuroFilterTrack(g, seen, 30.0, {1.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(h[10], h[9]);
  EXPECT_DOUBLE_EQ(h[12], h[9]);
  EXPECT_NEAR(h[13], h[9] + Alpha(1.0, 4.0 / 30) * (x[13] - h[9]), 1e-15);
  // Leading missing frames take the first estimate.
  seen.assign(30, true);
  seen[0] = seen[1] = false;
  const auto l = OneEuroFilterTrack(x, seen, 30.0, {1.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(l[0], x[2]);
  EXPECT_DOUBLE_EQ(l[1], x[2]);
}

TEST(OneEuroFilter, JointsRejectBadOptions) {
  const torch::Tensor j = torch::zeros({5, 22, 3}, kF64);
  EXPECT_NE(testing::ErrorOf([&] { OneEuroJoints(j, {}, 30.0, {0.0, 0.0, 1.0}); }).find("min_cutoff_hz"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] { OneEuroJoints(j, {}, 0.0, {}); }).find("fps"), std::string::npos);
  EXPECT_EQ(OneEuroJoints(j, {}, 30.0, {}).sizes(), j.sizes());
}

}  // namespace
}  // namespace mdvae
