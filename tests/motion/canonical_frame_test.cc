#include "motion/canonical_frame.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "motion_test_helpers.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::MaxAbsDiff;
using testing::RandomSequence;


// A walking-like clip: upright (rest y-up turned to world z-up by Rx(90)), turned by
// `heading` about z, with small random wobbles, away from the origin.
MotionSequence UprightSequence(int64_t n, double heading, uint64_t seed) {
  MotionSequence s = RandomSequence(n, 30.0, 90, seed, 4);
  const torch::Tensor up = AxisAngleToMatrix(torch::tensor({M_PI / 2, 0.0, 0.0}, kF64));
  const torch::Tensor turn = AxisAngleToMatrix(torch::tensor({0.0, 0.0, heading}, kF64));
  const torch::Tensor wobble = AxisAngleToMatrix(s.root_orient * 0.1);
  s.root_orient = MatrixToAxisAngle(torch::matmul(torch::matmul(turn, up), wobble));
  s.trans = s.trans + torch::tensor({3.0, -2.0, 0.0}, kF64);
  return s;
}

TEST(CanonicalFrameTest, FramePelvisAtOriginFacingPlusY) {
  const torch::Tensor rest_pelvis = torch::tensor({0.01, 0.05, 0.92}, kF64);
  for (double heading : {0.0, 1.0, -2.5, 3.1}) {
    const MotionSequence s = UprightSequence(5, heading, 31);
    const CanonicalSequence c = CanonicalizeSequence(s, rest_pelvis);
    const torch::Tensor pelvis0 = c.seq.trans[0] + rest_pelvis;
    EXPECT_LT(pelvis0[0].abs().item<double>(), 1e-12);
    EXPECT_LT(pelvis0[1].abs().item<double>(), 1e-12);
    EXPECT_NEAR(pelvis0[2].item<double>(), (s.trans[0][2] + rest_pelvis[2]).item<double>(), 1e-12);
    const torch::Tensor forward = AxisAngleToMatrix(c.seq.root_orient[0]).select(1, 2);
    EXPECT_LT(forward[0].abs().item<double>(), 1e-12) << heading;
    EXPECT_GT(forward[1].item<double>(), 0.9) << heading;
    EXPECT_EQ(c.transform.origin[2], 0.0);
    // Body pose, hands, betas are untouched.
    EXPECT_TRUE(torch::equal(c.seq.pose_body, s.pose_body));
    EXPECT_TRUE(torch::equal(c.seq.pose_hand, s.pose_hand));
  }
}

TEST(CanonicalFrameTest, YawForAKnownHeading) {
  // Rx(90) faces world -y; turning that to +y is a half turn.
  const torch::Tensor R = AxisAngleToMatrix(torch::tensor({M_PI / 2, 0.0, 0.0}, kF64));
  const CanonicalTransform t = CanonicalTransformFromFrame(R, torch::tensor({1.0, 2.0, 0.9}, kF64));
  EXPECT_NEAR(std::abs(std::remainder(t.yaw, 2 * M_PI)), M_PI, 1e-12);
  EXPECT_EQ(t.origin, (std::array<double, 3>{1.0, 2.0, 0.0}));
  // Facing +x (Rz(90) Rx(90)): turn by +90 degrees.
  const torch::Tensor Rx = torch::matmul(AxisAngleToMatrix(torch::tensor({0.0, 0.0, M_PI / 2}, kF64)), R);
  EXPECT_NEAR(CanonicalTransformFromFrame(Rx, torch::zeros({3}, kF64)).yaw, M_PI / 2, 1e-12);
}

TEST(CanonicalFrameTest, VerticalForwardFallsBackToTheRightAxis) {
  // Identity root: the model's forward +z is world up; its right (-x) must go to +x.
  const CanonicalTransform t = CanonicalTransformFromFrame(torch::eye(3, kF64), torch::zeros({3}, kF64));
  const torch::Tensor right = TransformRotations(t, torch::eye(3, kF64)).select(1, 0) * -1.0;
  EXPECT_LT(MaxAbsDiff(right, torch::tensor({1.0, 0.0, 0.0}, kF64)), 1e-12);
}

TEST(CanonicalFrameTest, InverseRestoresTheInput) {
  const torch::Tensor rest_pelvis = torch::tensor({0.02, 0.1, 0.88}, kF64);
  const MotionSequence s = UprightSequence(6, 0.7, 32);
  const CanonicalSequence c = CanonicalizeSequence(s, rest_pelvis);
  const CanonicalTransform inv = c.transform.Inverse();
  const MotionSequence back = TransformSequence(inv, c.seq, rest_pelvis);
  EXPECT_LT(MaxAbsDiff(back.trans, s.trans), 1e-12);
  EXPECT_LT(MaxAbsDiff(AxisAngleToMatrix(back.root_orient), AxisAngleToMatrix(s.root_orient)), 1e-12);
  EXPECT_LT(MaxAbsDiff(back.root_orient, s.root_orient), 1e-10);
  const torch::Tensor p = torch::randn({4, 22, 3}, kF64);
  EXPECT_LT(MaxAbsDiff(TransformPoints(inv, TransformPoints(c.transform, p)), p), 1e-12);
  EXPECT_NEAR(inv.Inverse().yaw, c.transform.yaw, 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(inv.Inverse().origin[k], c.transform.origin[k], 1e-12);
}

TEST(CanonicalFrameTest, StateTransformInverts) {
  const MotionSequence s = UprightSequence(5, -1.3, 33);
  const torch::Tensor x = PackState(s.root_orient, s.pose_body, s.trans, torch::randn({5, 22, 3}, kF64));
  const CanonicalState c = CanonicalizeState(x);
  const UnpackedState u = UnpackState(c.x);
  EXPECT_LT(u.joints[0][0].narrow(0, 0, 2).abs().max().item<double>(), 1e-12);
  EXPECT_LT(MaxAbsDiff(TransformState(c.transform.Inverse(), c.x), x), 1e-10);
  EXPECT_TRUE(torch::equal(StateLayout::kPoseBody.Of(c.x), StateLayout::kPoseBody.Of(x)));
}

TEST(CanonicalFrameTest, BatchedTransformsEqualTheOneWindowForms) {
  // Four "windows" of 6 frames, each with a transform from a different sequence.
  std::vector<torch::Tensor> rows;
  std::vector<CanonicalTransform> transforms;
  for (int k = 0; k < 4; ++k) {
    const MotionSequence s = UprightSequence(6, 0.7 * k - 1.0, 50 + k);
    rows.push_back(PackState(s.root_orient, s.pose_body, s.trans, torch::randn({6, 22, 3}, kF64)));
    transforms.push_back(CanonicalizeState(rows.back()).transform);
  }
  const torch::Tensor x = torch::stack(rows);  // [4,6,D]
  const std::vector<CanonicalTransform> of_states = CanonicalTransformsOfStates(x.select(1, 0));
  ASSERT_EQ(of_states.size(), 4u);
  const torch::Tensor batched = TransformStates(transforms, x);
  const torch::Tensor points = torch::randn({4, 6, 22, 3}, kF64);
  const torch::Tensor batched_points = TransformPointSets(transforms, points);
  for (int k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(of_states[k].yaw, transforms[k].yaw);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(of_states[k].origin[i], transforms[k].origin[i]);
    EXPECT_LT(MaxAbsDiff(batched[k], TransformState(transforms[k], rows[k])), 1e-12);
    EXPECT_LT(MaxAbsDiff(batched_points[k], TransformPoints(transforms[k], points[k])), 1e-12);
  }
  EXPECT_LT(MaxAbsDiff(TransformStates(InverseTransforms(transforms), batched), x), 1e-10);
  // From roots: the rotation of the axis-angle root and the pelvis joint give the same.
  const UnpackedState first = UnpackState(x.select(1, 0));
  const std::vector<CanonicalTransform> of_roots =
      CanonicalTransformsOfRoots(AxisAngleToMatrix(first.root_orient), first.joints.select(1, 0));
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(of_roots[k].yaw, transforms[k].yaw, 1e-12);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(of_roots[k].origin[i], transforms[k].origin[i], 1e-12);
  }
  EXPECT_EQ(testing::ErrorOf([&] { CanonicalTransformsOfRoots(torch::eye(3, kF64), torch::zeros({3}, kF64)); }),
            "canonical frame: root rotations must be [W,3,3] and pelvis positions [W,3]");
  EXPECT_EQ(testing::ErrorOf([&] { TransformStates({transforms[0]}, x); }),
            "canonical frame: states must be [W,...,201] with one transform per row");
}

class CanonicalFrameWithBodyModelTest : public ::testing::Test {
 protected:
  BodyModel model_{testing::TinyBodyModelData(), torch::kFloat64};
};

TEST_F(CanonicalFrameWithBodyModelTest, ForwardKinematicsOfCanonicalParametersMatchesCanonicalJoints) {
  const MotionSequence s = UprightSequence(6, 2.2, 34);
  const CanonicalSequence c = CanonicalizeSequence(s, model_);
  const torch::Tensor world = SequenceJoints(s, model_);
  const torch::Tensor canon = SequenceJoints(c.seq, model_);
  EXPECT_LT(MaxAbsDiff(canon, TransformPoints(c.transform, world)), 1e-12);
  // The FK pelvis of frame 0 really stands at x = y = 0, at its world height.
  EXPECT_LT(canon[0][0].narrow(0, 0, 2).abs().max().item<double>(), 1e-12);
  EXPECT_NEAR(canon[0][0][2].item<double>(), world[0][0][2].item<double>(), 1e-12);
  // RestPelvis is the FK pelvis minus trans.
  EXPECT_LT(MaxAbsDiff(RestPelvis(model_, s.betas), world[3][0] - s.trans[3]), 1e-12);
}

TEST_F(CanonicalFrameWithBodyModelTest, StateCanonicalisationMatchesSequenceCanonicalisation) {
  const MotionSequence s = UprightSequence(5, -0.4, 35);
  const CanonicalSequence c = CanonicalizeSequence(s, model_);
  const CanonicalState cs = CanonicalizeState(StateFromSequence(s, model_, torch::kFloat64));
  EXPECT_NEAR(cs.transform.yaw, c.transform.yaw, 1e-12);
  EXPECT_LT(MaxAbsDiff(cs.x, StateFromSequence(c.seq, model_, torch::kFloat64)), 1e-9);
}

}  // namespace
}  // namespace mdvae
