#include "denoise/internal/analytic_joint_ik.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "denoise/joint_ik.h"
#include "geometry/rotations.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;


// A root with three children (two "hips" and a "spine") and one bone below the first hip.
std::vector<int64_t> SmallTree() { return {-1, 0, 0, 0, 1}; }
torch::Tensor SmallRest() {
  return torch::tensor({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {1.0, -1.0, 0.0}},
                       kF64);
}

torch::Tensor Rz(double a) {
  return torch::tensor({{std::cos(a), -std::sin(a), 0.0}, {std::sin(a), std::cos(a), 0.0}, {0.0, 0.0, 1.0}}, kF64);
}

TEST(AnalyticJointIk, RootKabschAndSwingMatchAHandSolution) {
  // Root turned 90 deg about z and moved by t; the bone below joint 1 bent from rest -y to
  // -z in the root frame: the minimal rotation doing that is Rx(+90 deg).
  const auto rest = SmallRest();
  const auto r = Rz(M_PI / 2);
  const auto t = torch::tensor({0.5, -1.0, 2.0}, kF64);
  auto y = rest.matmul(r.t()) + t;
  y[4] = y[1] + r.matmul(torch::tensor({0.0, 0.0, -1.0}, kF64));
  const AnalyticIkResult ik = AnalyticJointIk(SmallTree(), rest, y.unsqueeze(0), torch::ones({1, 5}, kF64));
  const auto rx = torch::tensor({{1.0, 0.0, 0.0}, {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}}, kF64);
  EXPECT_TRUE(torch::allclose(ik.rotations[0][0], r, 1e-9, 1e-9)) << ik.rotations[0][0];
  EXPECT_TRUE(torch::allclose(ik.rotations[0][1], rx, 1e-9, 1e-9)) << ik.rotations[0][1];
  // Leaves (2, 3, 4) have no child to aim at: identity.
  for (int j : {2, 3, 4}) EXPECT_TRUE(torch::allclose(ik.rotations[0][j], torch::eye(3, kF64)));
  EXPECT_TRUE(torch::allclose(ik.trans[0], t, 1e-9, 1e-9));  // rest pelvis at the origin
}

TEST(AnalyticJointIk, MissingJointsGiveIdentityAndNoNaN) {
  const auto rest = SmallRest();
  auto y = torch::full({2, 5, 3}, NAN, kF64);
  y[1] = rest + 1.0;
  auto w = torch::zeros({2, 5}, kF64);  // frame 0: nothing observed
  w[1][0] = 1.0;                        // frame 1: only the pelvis
  const AnalyticIkResult ik = AnalyticJointIk(SmallTree(), rest, y, w);
  EXPECT_TRUE(torch::isfinite(ik.rotations).all().item<bool>());
  EXPECT_TRUE(torch::allclose(ik.rotations, torch::eye(3, kF64).expand({2, 5, 3, 3})));
  EXPECT_TRUE(torch::allclose(ik.trans[0], torch::zeros({3}, kF64)));
  EXPECT_TRUE(torch::allclose(ik.trans[1], torch::ones({3}, kF64)));
}

TEST(AnalyticJointIk, ReproducesCleanBodyJoints) {
  // Clean FK joints of the same skeleton: the tree walk is exact (up to twists, which do
  // not move joints), so compare joints, not rotations.
  const BodyModel body = TinyBody();
  const MotionSequence seq = SyntheticMotion(12);
  const auto target = SequenceJoints(seq, body).to(torch::kFloat64);
  const MotionSequence fit = FitJointsIk(body, target, torch::ones({12, 22}, torch::kBool), torch::Tensor(), 30.0);
  const auto err = (SequenceJoints(fit, body).to(torch::kFloat64) - target).norm(2, -1);
  EXPECT_LT(err.max().item<double>(), 1e-4) << err.max().item<double>();  // float32 body
}

TEST(AnalyticJointIk, NoisyJointsStayWithinNoiseOfTheCleanOnes) {
  const BodyModel body = TinyBody();
  const MotionSequence seq = SyntheticMotion(60);
  const auto clean = SequenceJoints(seq, body).to(torch::kFloat64);
  torch::manual_seed(5);
  const auto noisy = clean + 0.04 * torch::randn_like(clean);  // 4 cm per coordinate: ~6.9 cm per joint
  const auto mask = torch::ones({60, 22}, torch::kBool);
  const MotionSequence fit = FitJointsIk(body, noisy, mask, torch::Tensor(), 30.0);
  const auto err = (SequenceJoints(fit, body).to(torch::kFloat64) - clean).norm(2, -1);
  const double input_err = (noisy - clean).norm(2, -1).mean().item<double>();
  EXPECT_LT(err.mean().item<double>(), input_err * 1.25) << err.mean().item<double>() << " vs " << input_err;
  EXPECT_TRUE(torch::isfinite(fit.pose_body).all().item<bool>());
}

TEST(AnalyticJointIk, RejectsTreesOutOfParentFirstOrder) {
  EXPECT_EQ(testing::ErrorOf([] {
              AnalyticJointIk({-1, 2, 0}, torch::zeros({3, 3}), torch::zeros({1, 3, 3}), torch::ones({1, 3}));
            }),
            "analytic IK: joint 1 has parent 2, need 0 <= parent < 1");
  EXPECT_EQ(testing::ErrorOf([] {
              AnalyticJointIk({-1, 0}, torch::zeros({2, 3}), torch::zeros({1, 3, 3}), torch::ones({1, 3}));
            }),
            "analytic IK: joints must be [N,2,3], got [1, 3, 3]");
}

}  // namespace
}  // namespace mdvae
