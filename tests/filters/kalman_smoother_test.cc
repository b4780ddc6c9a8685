#include "filters/kalman_smoother.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace mdvae {
namespace {

// The smoother's posterior mean by brute force: the states s_0..s_{N-1} (2N unknowns) that
// minimise the Gaussian negative log-posterior of kalman_smoother.h, from its normal equations.
std::vector<double> LeastSquaresPositions(const std::vector<double>& z, const std::vector<bool>& seen, double fps,
                                          const KalmanSmootherOptions& o) {
  const int n = static_cast<int>(z.size());
  const double dt = 1.0 / fps, q = o.process_noise;
  Eigen::Matrix2d f, qm;
  f << 1, dt, 0, 1;
  qm << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
  const Eigen::Matrix2d qi = qm.inverse();
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  int first = 0;
  while (!seen[first]) ++first;
  // Prior on s_0.
  a(0, 0) += 1 / o.initial_position_var;
  a(1, 1) += 1 / o.initial_velocity_var;
  b(0) += z[first] / o.initial_position_var;
  // Dynamics: (s_{t+1} - F s_t)' Q^-1 (s_{t+1} - F s_t), D = [-F I].
  for (int t = 0; t + 1 < n; ++t) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(2, 2 * n);
    d.block(0, 2 * t, 2, 2) = -f;
    d.block(0, 2 * t + 2, 2, 2) = Eigen::Matrix2d::Identity();
    a += d.transpose() * qi * d;
  }
  for (int t = 0; t < n; ++t) {
    if (!seen[t]) continue;
    a(2 * t, 2 * t) += 1 / o.measurement_noise;
    b(2 * t) += z[t] / o.measurement_noise;
  }
  const Eigen::VectorXd s = a.ldlt().solve(b);
  std::vector<double> p(n);
  for (int t = 0; t < n; ++t) p[t] = s(2 * t);
  return p;
}

TEST(KalmanSmoother, EqualsTheLeastSquaresPosteriorOnATinySequence) {
  const std::vector<double> z = {0.10, 0.18, 0.05, 0.30, 0.42, 0.35, 0.50};
  const std::vector<bool> seen(z.size(), true);
  for (double q : {0.1, 5.0}) {
    const KalmanSmootherOptions o{q, 0.01, 0.5, 2.0};
    const auto kalman = KalmanSmoothTrack(z, seen, 10.0, o);
    const auto ls = LeastSquaresPositions(z, seen, 10.0, o);
    for (size_t t = 0; t < z.size(); ++t) EXPECT_NEAR(kalman[t], ls[t], 1e-10) << "q " << q << " t " << t;
  }
}

TEST(KalmanSmoother, MissingEntriesAreSkippedUpdates) {
  std::vector<double> z = {0.0, 0.1, NAN, NAN, 0.45, 0.5, NAN, 0.7};
  std::vector<bool> seen = {false, true, false, false, true, true, false, true};
  z[0] = 123.0;  // not observed: must not be read
  const KalmanSmootherOptions o{2.0, 0.004, 1.0, 10.0};
  const auto kalman = KalmanSmoothTrack(z, seen, 30.0, o);
  const auto ls = LeastSquaresPositions(z, seen, 30.0, o);
  for (size_t t = 0; t < z.size(); ++t) {
    EXPECT_TRUE(std::isfinite(kalman[t])) << t;
    EXPECT_NEAR(kalman[t], ls[t], 1e-10) << t;
  }
  // Nothing observed: no estimate.
  const auto none = KalmanSmoothTrack(z, std::vector<bool>(z.size(), false), 30.0, o);
  EXPECT_TRUE(std::isnan(none[3]));
}

TEST(KalmanSmoother, JointsFollowTheMaskAndRejectBadNoise) {
  torch::Tensor j = torch::rand({10, 22, 3}, kF64);
  torch::Tensor mask = torch::ones({10, 22}, torch::kBool);
  mask.select(1, 4).fill_(false);  // joint 4 never observed
  const torch::Tensor y = KalmanSmoothJoints(j, mask, 30.0, {});
  EXPECT_TRUE(torch::isnan(y.select(1, 4)).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(y.select(1, 3)).all().item<bool>());
  EXPECT_NE(testing::ErrorOf([&] { KalmanSmoothJoints(j, mask, 30.0, {0.0, 1e-3, 1, 1}); }).find("finite and > 0"),
            std::string::npos);
}

}  // namespace
}  // namespace mdvae
