#include "denoise/joint_ik.h"

#include <gtest/gtest.h>

#include "common/error.h"

#include "denoise/denoise_test_util.h"
#include "geometry/rotations.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;

TEST(JointIk, RigidStartRecoversARigidMotion) {
    torch::manual_seed(4);
  const auto rest = torch::randn({22, 3}, kF64);
  const auto r = AxisAngleToMatrix(torch::tensor({{0.3, -1.0, 2.0}}, kF64));
  const auto t = torch::tensor({{0.5, 1.0, -2.0}}, kF64);
  // SMPL rotates about the pelvis: joints = R (J - J0) + J0 + trans.
  const auto joints = (rest - rest[0]).matmul(r[0].t()) + rest[0] + t;
  torch::Tensor rot, trans;
  RigidStart(rest, joints.unsqueeze(0), torch::ones({1, 22}, kF64), &rot, &trans);
  EXPECT_TRUE(torch::allclose(rot, r, 1e-9, 1e-9));
  EXPECT_TRUE(torch::allclose(trans, t, 1e-9, 1e-9));
}

TEST(JointIk, FitsCleanJointsToWithinTwoMillimetres) {
  const BodyModel body = TinyBody();
  const MotionSequence seq = SyntheticMotion(8);
  const auto target = SequenceJoints(seq, body).to(torch::kFloat64);
  auto mask = torch::ones({8, 22}, torch::kBool);
  mask[2][10] = false;  // a missing joint: fitted from the others
  const MotionSequence fit = FitJointsIk(body, target, mask, torch::Tensor(), 30.0);
  const auto joints = SequenceJoints(fit, body).to(torch::kFloat64);
  const auto err = (joints - target).norm(2, -1);
  const auto observed = err.masked_select(mask);
  EXPECT_LT(observed.max().item<double>(), 0.002) << observed.max().item<double>();
  EXPECT_EQ(fit.root_orient.sizes(), (std::vector<int64_t>{8, 3}));
  EXPECT_EQ(fit.pose_body.sizes(), (std::vector<int64_t>{8, 63}));
}

TEST(JointIk, RootAloneMatchesTheFullAnalyticIk) {
  // A float64 body: the two paths differ only by rounding (FitJointsIk goes through cm), which in
  // float32 reaches ~1e-6 on some CPUs; in float64 anything above 1e-9 is a real disagreement.
  torch::manual_seed(7);
  const BodyModel body(MakeOpenBody(), torch::kFloat64);
  const MotionSequence seq = SyntheticMotion(9);
  const auto target = SequenceJoints(seq, body).to(torch::kFloat64) + 0.01 * torch::randn({9, 22, 3}, kF64);
  auto mask = torch::ones({9, 22}, torch::kBool);
  mask[4][1] = false;  // a hip missing: the root set changes on that frame
  const auto betas = 0.3 * torch::randn({body.num_betas()}, kF64);
  const MotionSequence full = FitJointsIk(body, target, mask, betas, 30.0);
  const RootIk root = FitRootIk(body, target, mask, betas);
  ASSERT_EQ(root.rotation.sizes(), (std::vector<int64_t>{9, 3, 3}));
  EXPECT_LT((root.rotation - AxisAngleToMatrix(full.root_orient)).abs().max().item<double>(), 1e-9);
  EXPECT_LT((root.trans - full.trans).abs().max().item<double>(), 1e-9);
  EXPECT_THROW(FitRootIk(body, target.narrow(1, 0, 21), mask.narrow(1, 0, 21), betas), Error);
}

TEST(JointIk, RejectsBadShapes) {
  const BodyModel body = TinyBody();
  EXPECT_THROW(FitJointsIk(body, torch::zeros({2, 21, 3}), torch::ones({2, 21}, torch::kBool),
                           torch::Tensor(), 30.0),
               Error);
}

}  // namespace
}  // namespace mdvae
