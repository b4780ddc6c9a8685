#include "geometry/rotations.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "test_support.h"

namespace mdvae {
namespace {

constexpr double kPi = 3.14159265358979323846;

torch::Tensor RandomAxisAngle(int64_t n, double max_angle, int seed) {
  torch::manual_seed(seed);
  torch::Tensor axis = torch::randn({n, 3}, torch::kFloat64);
  axis = axis / axis.norm(2, -1, true);
  torch::Tensor angle = torch::rand({n, 1}, torch::kFloat64) * max_angle;
  return axis * angle;
}

using testing::MaxAbsDiff;

torch::Tensor Mat(std::initializer_list<double> v) {
  return torch::tensor(std::vector<double>(v), torch::kFloat64).reshape({3, 3});
}

TEST(AxisAngleToMatrix, NinetyDegreesAboutEachAxis) {
  const double h = kPi / 2;
  EXPECT_LT(MaxAbsDiff(AxisAngleToMatrix(torch::tensor({h, 0.0, 0.0}, torch::kFloat64)),
                       Mat({1, 0, 0, 0, 0, -1, 0, 1, 0})),
            1e-15);
  EXPECT_LT(MaxAbsDiff(AxisAngleToMatrix(torch::tensor({0.0, h, 0.0}, torch::kFloat64)),
                       Mat({0, 0, 1, 0, 1, 0, -1, 0, 0})),
            1e-15);
  EXPECT_LT(MaxAbsDiff(AxisAngleToMatrix(torch::tensor({0.0, 0.0, h}, torch::kFloat64)),
                       Mat({0, -1, 0, 1, 0, 0, 0, 0, 1})),
            1e-15);
}

TEST(AxisAngleToMatrix, ZeroIsIdentityAndTinyAnglesAreFirstOrder) {
  EXPECT_EQ(MaxAbsDiff(AxisAngleToMatrix(torch::zeros({3}, torch::kFloat64)),
                       torch::eye(3, torch::kFloat64)),
            0.0);
  // The Taylor branch (theta^2 < 1e-6) agrees with Rodrigues evaluated directly.
  for (double scale : {1e-6, 2.6e-4, 2.7e-4}) {
    const double x = 1 * scale, y = -2 * scale, z = 3 * scale;
    const double t = std::sqrt(x * x + y * y + z * z);
    const double a = std::sin(t) / t, b = (1 - std::cos(t)) / (t * t);
    const torch::Tensor K = Mat({0, -z, y, z, 0, -x, -y, x, 0});
    const torch::Tensor expected =
        torch::eye(3, torch::kFloat64) + a * K + b * torch::matmul(K, K);
    const torch::Tensor R = AxisAngleToMatrix(torch::tensor({x, y, z}, torch::kFloat64));
    EXPECT_LT(MaxAbsDiff(R, expected), 1e-15) << scale;
  }
}

TEST(AxisAngleToMatrix, ResultIsOrthonormalForAnyLeadingShape) {
  const torch::Tensor aa = RandomAxisAngle(24, 3.0, 1).reshape({2, 3, 4, 3});
  const torch::Tensor R = AxisAngleToMatrix(aa);
  ASSERT_EQ(R.sizes(), (std::vector<int64_t>{2, 3, 4, 3, 3}));
  EXPECT_LT(MaxAbsDiff(torch::matmul(R, R.transpose(-1, -2)),
                       torch::eye(3, torch::kFloat64).expand_as(R)),
            1e-14);
  EXPECT_LT(MaxAbsDiff(torch::det(R), torch::ones({2, 3, 4}, torch::kFloat64)), 1e-14);
}

TEST(AxisAngleToMatrix, GradientMatchesFiniteDifferencesIncludingZero) {
  std::vector<torch::Tensor> points = {torch::zeros({3}, torch::kFloat64),
                                       torch::tensor({1e-4, 0.0, -5e-4}, torch::kFloat64),
                                       torch::tensor({0.3, -1.2, 0.7}, torch::kFloat64),
                                       torch::tensor({0.0, 0.0, 3.1}, torch::kFloat64)};
  const torch::Tensor weights = torch::arange(9, torch::kFloat64).reshape({3, 3}) - 4.0;
  auto f = [&](const torch::Tensor& aa) { return (AxisAngleToMatrix(aa) * weights).sum(); };
  for (const torch::Tensor& p : points) {
    torch::Tensor x = p.clone().requires_grad_(true);
    f(x).backward();
    const torch::Tensor g = x.grad();
    ASSERT_FALSE(torch::isnan(g).any().item<bool>());
    for (int d = 0; d < 3; ++d) {
      const double eps = 1e-6;
      torch::Tensor e = torch::zeros({3}, torch::kFloat64);
      e[d] = eps;
      const double fd = (f(p + e).item<double>() - f(p - e).item<double>()) / (2 * eps);
      EXPECT_NEAR(g[d].item<double>(), fd, 1e-8) << "at " << p << " component " << d;
    }
  }
}

TEST(MatrixToAxisAngle, RoundTripsAndNearPi) {
  const torch::Tensor aa = RandomAxisAngle(500, kPi - 1e-3, 2);
  EXPECT_LT(MaxAbsDiff(MatrixToAxisAngle(AxisAngleToMatrix(aa)), aa), 1e-12);
  // Exactly pi and within 1e-7 of it: the matrix is recovered (axis sign is free at pi).
  const torch::Tensor near_pi =
      torch::tensor({{kPi, 0.0, 0.0}, {0.0, 0.0, -kPi}, {0.0, kPi - 1e-7, 0.0},
                     {kPi / std::sqrt(3.0), kPi / std::sqrt(3.0), -kPi / std::sqrt(3.0)}},
                    torch::kFloat64);
  const torch::Tensor back = MatrixToAxisAngle(AxisAngleToMatrix(near_pi));
  EXPECT_LT(MaxAbsDiff(AxisAngleToMatrix(back), AxisAngleToMatrix(near_pi)), 1e-12);
  EXPECT_LT(MaxAbsDiff(back.norm(2, -1), near_pi.norm(2, -1)), 1e-9);
  EXPECT_EQ(MaxAbsDiff(MatrixToAxisAngle(torch::eye(3, torch::kFloat64)),
                       torch::zeros({3}, torch::kFloat64)),
            0.0);
}

TEST(MatrixToAxisAngle, Float32RoundTrip) {
  const torch::Tensor aa = RandomAxisAngle(200, 3.0, 3).to(torch::kFloat32);
  const torch::Tensor back = MatrixToAxisAngle(AxisAngleToMatrix(aa));
  EXPECT_EQ(back.scalar_type(), torch::kFloat32);
  EXPECT_LT(MaxAbsDiff(back, aa), 2e-5);
}

TEST(Rot6d, RoundTripAndGramSchmidt) {
  const torch::Tensor R = AxisAngleToMatrix(RandomAxisAngle(100, kPi, 4));
  const torch::Tensor r6 = MatrixToRot6d(R);
  ASSERT_EQ(r6.sizes(), (std::vector<int64_t>{100, 6}));
  EXPECT_EQ(MaxAbsDiff(r6.narrow(-1, 0, 3), R.select(-1, 0)), 0.0);  // columns, not rows
  EXPECT_LT(MaxAbsDiff(Rot6dToMatrix(r6), R), 1e-14);
  // A scaled, skewed pair gives the same rotation.
  const torch::Tensor skewed = torch::cat(
      {3.0 * R.select(-1, 0), 0.5 * R.select(-1, 1) + 2.0 * R.select(-1, 0)}, -1);
  EXPECT_LT(MaxAbsDiff(Rot6dToMatrix(skewed), R), 1e-13);
}

TEST(Quaternion, KnownValuesAndRoundTrips) {
  const double c = std::cos(kPi / 4), s = std::sin(kPi / 4);
  const torch::Tensor qz = torch::tensor({c, 0.0, 0.0, s}, torch::kFloat64);  // 90 deg about z
  EXPECT_LT(MaxAbsDiff(QuaternionToMatrix(qz), Mat({0, -1, 0, 1, 0, 0, 0, 0, 1})), 1e-15);
  EXPECT_LT(MaxAbsDiff(AxisAngleToQuaternion(torch::tensor({0.0, 0.0, kPi / 2}, torch::kFloat64)),
                       qz),
            1e-15);
  const torch::Tensor aa = RandomAxisAngle(300, kPi, 5);
  const torch::Tensor q = AxisAngleToQuaternion(aa);
  EXPECT_LT(MaxAbsDiff(QuaternionToMatrix(q), AxisAngleToMatrix(aa)), 1e-14);
  const torch::Tensor qm = MatrixToQuaternion(AxisAngleToMatrix(aa));
  EXPECT_TRUE((qm.select(-1, 0) >= 0).all().item<bool>());
  EXPECT_LT(MaxAbsDiff(qm, q), 1e-13);  // angles < pi so q has w > 0 already
  EXPECT_LT(MaxAbsDiff(QuaternionToAxisAngle(q), aa), 1e-12);
  EXPECT_LT(MaxAbsDiff(QuaternionToAxisAngle(-q), aa), 1e-12);  // double cover
  EXPECT_LT(MaxAbsDiff(QuaternionToMatrix(2.5 * q), QuaternionToMatrix(q)), 1e-14);
}

TEST(Quaternion, MatrixToQuaternionGradientIsFinite) {
  // Each of the four Shepperd branches selected once: identity and 180 deg about x, y, z.
  const torch::Tensor aa = torch::tensor(
      {{0.0, 0.0, 0.0}, {3.0, 0.1, 0.0}, {0.0, 3.0, 0.1}, {0.1, 0.0, 3.0}}, torch::kFloat64);
  torch::Tensor x = aa.clone().requires_grad_(true);
  MatrixToAxisAngle(AxisAngleToMatrix(x)).sum().backward();
  EXPECT_FALSE(torch::isnan(x.grad()).any().item<bool>());
  // The composition is the identity map, so its Jacobian sums are ones.
  EXPECT_LT(MaxAbsDiff(x.grad(), torch::ones({4, 3}, torch::kFloat64)), 1e-9);
}

TEST(QuaternionSlerp, EndpointsMidpointAndShortestPath) {
  const torch::Tensor q0 = AxisAngleToQuaternion(torch::tensor({0.0, 0.0, 0.2}, torch::kFloat64));
  const torch::Tensor q1 = AxisAngleToQuaternion(torch::tensor({0.0, 0.0, 1.4}, torch::kFloat64));
  EXPECT_LT(MaxAbsDiff(QuaternionSlerp(q0, q1, torch::tensor(0.0, torch::kFloat64)), q0), 1e-15);
  EXPECT_LT(MaxAbsDiff(QuaternionSlerp(q0, q1, torch::tensor(1.0, torch::kFloat64)), q1), 1e-15);
  const torch::Tensor mid = QuaternionSlerp(q0, q1, torch::tensor(0.25, torch::kFloat64));
  EXPECT_LT(MaxAbsDiff(QuaternionToAxisAngle(mid), torch::tensor({0.0, 0.0, 0.5}, torch::kFloat64)),
            1e-14);
  // -q1 is the same rotation: slerp goes the short way and gives the same midpoint rotation.
  const torch::Tensor mid_flipped = QuaternionSlerp(q0, -q1, torch::tensor(0.25, torch::kFloat64));
  EXPECT_LT(MaxAbsDiff(QuaternionToMatrix(mid_flipped), QuaternionToMatrix(mid)), 1e-14);
}

TEST(QuaternionSlerp, BatchedTAndTinyAngleFallback) {
  const torch::Tensor aa = RandomAxisAngle(8, 2.0, 6);
  const torch::Tensor q0 = AxisAngleToQuaternion(aa);
  const torch::Tensor q1 = AxisAngleToQuaternion(aa * 1.5);
  const torch::Tensor t = torch::full({8}, 0.5, torch::kFloat64);
  const torch::Tensor mid = QuaternionSlerp(q0, q1, t);
  EXPECT_LT(MaxAbsDiff(QuaternionToAxisAngle(mid), aa * 1.25), 1e-12);
  EXPECT_TRUE(torch::equal(QuaternionSlerp(q0, q1, t.unsqueeze(-1)), mid));
  // Identical inputs: no NaN, and the gradient through t is finite.
  torch::Tensor tt = torch::tensor({0.3}, torch::kFloat64).requires_grad_(true);
  const torch::Tensor same = QuaternionSlerp(q0[0], q0[0], tt);
  EXPECT_LT(MaxAbsDiff(same, q0[0]), 1e-15);
  same.sum().backward();
  EXPECT_FALSE(torch::isnan(tt.grad()).any().item<bool>());
}

TEST(Euler, NinetyDegreesAndComposition) {
  const double h = kPi / 2;
  const torch::Tensor a = torch::tensor({h, 0.0, 0.0}, torch::kFloat64);
  EXPECT_LT(MaxAbsDiff(EulerToMatrix(a, "XYZ"), Mat({1, 0, 0, 0, 0, -1, 0, 1, 0})), 1e-15);
  EXPECT_LT(MaxAbsDiff(EulerToMatrix(a, "YXZ"), Mat({0, 0, 1, 0, 1, 0, -1, 0, 0})), 1e-15);
  EXPECT_LT(MaxAbsDiff(EulerToMatrix(a, "ZYX"), Mat({0, -1, 0, 1, 0, 0, 0, 0, 1})), 1e-15);
  // "ZXY" is Rz(a0) Rx(a1) Ry(a2) acting on column vectors (BVH).
  const torch::Tensor angles = torch::tensor({0.3, -0.7, 1.1}, torch::kFloat64);
  auto about = [](double x, double y, double z) {
    return AxisAngleToMatrix(torch::tensor({x, y, z}, torch::kFloat64));
  };
  const torch::Tensor expected =
      torch::matmul(torch::matmul(about(0, 0, 0.3), about(-0.7, 0, 0)), about(0, 1.1, 0));
  EXPECT_LT(MaxAbsDiff(EulerToMatrix(angles, "ZXY"), expected), 1e-15);
  EXPECT_TRUE(torch::equal(EulerToMatrix(angles, "zxy"), EulerToMatrix(angles, "ZXY")));
}

TEST(Euler, RoundTripInAllSixOrders) {
  torch::manual_seed(7);
  torch::Tensor angles = (torch::rand({200, 3}, torch::kFloat64) * 2 - 1) * kPi;
  angles.select(-1, 1).mul_(0.5 * 0.999);  // middle angle in (-pi/2, pi/2)
  for (const char* order : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) {
    const torch::Tensor R = EulerToMatrix(angles, order);
    EXPECT_LT(MaxAbsDiff(MatrixToEuler(R, order), angles), 1e-11) << order;
    // Gimbal lock: a different triple, but the same matrix.
    const torch::Tensor locked = torch::tensor({0.4, kPi / 2, -0.9}, torch::kFloat64);
    const torch::Tensor RL = EulerToMatrix(locked, order);
    EXPECT_LT(MaxAbsDiff(EulerToMatrix(MatrixToEuler(RL, order), order), RL), 1e-12) << order;
  }
}

TEST(Rotations, BadInputsThrowOneLineErrors) {
  try {
    EulerToMatrix(torch::zeros({3}), "XXY");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "EulerToMatrix: Euler order 'XXY' is not one of XYZ, XZY, YXZ, YZX, ZXY, ZYX");
  }
  try {
    AxisAngleToMatrix(torch::zeros({2, 4}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "AxisAngleToMatrix: expected a float32/float64 tensor of shape [...,3], got "
                 "Float [2, 4]");
  }
  EXPECT_THROW(MatrixToEuler(torch::zeros({3, 3}), "XY"), Error);
  EXPECT_THROW(QuaternionToMatrix(torch::zeros({4}, torch::kLong)), Error);
}

}  // namespace
}  // namespace mdvae
