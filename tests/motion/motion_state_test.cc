#include "motion/motion_state.h"

#include <gtest/gtest.h>

#include "geometry/rotations.h"
#include "motion_test_helpers.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::MaxAbsDiff;
using testing::RandomSequence;


TEST(StateLayoutTest, BlocksTileTheState) {
  EXPECT_EQ(StateLayout::kTrans.offset, 0);
  EXPECT_EQ(StateLayout::kTrans.size, 3);
  EXPECT_EQ(StateLayout::kRootOrient.offset, 3);
  EXPECT_EQ(StateLayout::kRootOrient.size, 6);
  EXPECT_EQ(StateLayout::kPoseBody.offset, 9);
  EXPECT_EQ(StateLayout::kPoseBody.size, 126);
  EXPECT_EQ(StateLayout::kJoints.offset, 135);
  EXPECT_EQ(StateLayout::kJoints.size, 66);
  EXPECT_EQ(StateLayout::kDim, 201);
  EXPECT_EQ(kStateUnitsPerMetre, 100.0);
  EXPECT_EQ(kRotationScale, 50.0);
}

TEST(MotionStateTest, UnitsOfTheIdentityFrame) {
  const torch::Tensor x = PackState(torch::zeros({1, 3}, kF64), torch::zeros({1, 63}, kF64),
                                    torch::tensor({{1.5, -0.25, 0.9}}, kF64),
                                    torch::full({1, 22, 3}, 0.01, kF64));
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{1, 201}));
  EXPECT_LT(MaxAbsDiff(StateLayout::kTrans.Of(x)[0], torch::tensor({150.0, -25.0, 90.0}, kF64)), 1e-12);
  // Identity 6D = (c0, c1) = (1,0,0, 0,1,0) x 50.
  const torch::Tensor id6 = torch::tensor({50.0, 0.0, 0.0, 0.0, 50.0, 0.0}, kF64);
  EXPECT_TRUE(torch::equal(StateLayout::kRootOrient.Of(x)[0], id6));
  EXPECT_TRUE(torch::equal(StateLayout::kPoseBody.Of(x)[0].narrow(0, 120, 6), id6));
  EXPECT_LT(MaxAbsDiff(StateLayout::kJoints.Of(x), torch::ones({1, 66}, kF64)), 1e-12);
}

TEST(MotionStateTest, SixDBlockIsTheFirstTwoColumnsScaled) {
  const torch::Tensor aa = torch::tensor({{0.3, -1.1, 0.7}}, kF64);
  const torch::Tensor x = PackState(aa, torch::zeros({1, 63}, kF64), torch::zeros({1, 3}, kF64),
                                    torch::zeros({1, 22, 3}, kF64));
  const torch::Tensor R = AxisAngleToMatrix(aa[0]);
  const torch::Tensor expected = torch::cat({R.select(1, 0), R.select(1, 1)}) * 50.0;
  EXPECT_LT(MaxAbsDiff(StateLayout::kRootOrient.Of(x)[0], expected), 1e-12);
}

TEST(MotionStateTest, PackUnpackRoundTripWithLeadingDims) {
  const MotionSequence s = RandomSequence(12, 30.0, 0, 21);
  const torch::Tensor joints = torch::randn({12, 22, 3}, kF64);
  const torch::Tensor x = PackState(s.root_orient.reshape({3, 4, 3}), s.pose_body.reshape({3, 4, 63}),
                                    s.trans.reshape({3, 4, 3}), joints.reshape({3, 4, 22, 3}));
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{3, 4, 201}));
  const UnpackedState u = UnpackState(x);
  EXPECT_LT(MaxAbsDiff(u.root_orient.reshape({12, 3}), s.root_orient), 1e-10);
  EXPECT_LT(MaxAbsDiff(u.pose_body.reshape({12, 63}), s.pose_body), 1e-10);
  EXPECT_LT(MaxAbsDiff(u.trans.reshape({12, 3}), s.trans), 1e-12);
  EXPECT_LT(MaxAbsDiff(u.joints.reshape({12, 22, 3}), joints), 1e-12);
  EXPECT_EQ(u.pose_body_mat.sizes(), (std::vector<int64_t>{3, 4, 21, 3, 3}));
  EXPECT_LT(MaxAbsDiff(u.root_orient_mat.reshape({12, 3, 3}), AxisAngleToMatrix(s.root_orient)), 1e-12);
  EXPECT_LT(MaxAbsDiff(u.pose_body_mat.reshape({12, 21, 3, 3}),
                       AxisAngleToMatrix(s.pose_body.reshape({12, 21, 3}))),
            1e-12);
  // Packing the unpacked parts gives the same state.
  EXPECT_LT(MaxAbsDiff(PackState(u.root_orient, u.pose_body, u.trans, u.joints), x), 1e-10);
}

TEST(MotionStateTest, StateFromSequenceUsesBodyModelJoints) {
  const BodyModel model(testing::TinyBodyModelData(), torch::kFloat64);
  MotionSequence s = RandomSequence(7, 30.0, 90, 22, 6);  // 6 betas: 2 beyond the model's 4
  const torch::Tensor x = StateFromSequence(s, model, torch::kFloat64, /*batch_frames=*/3);
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{7, 201}));
  const torch::Tensor pose = BodyPose(s, 24);
  const torch::Tensor fk =
      model.Forward(pose, s.betas.narrow(0, 0, 4).unsqueeze(0).expand({7, 4}), s.trans, false).joints;
  const UnpackedState u = UnpackState(x);
  EXPECT_LT(MaxAbsDiff(u.joints, fk.narrow(1, 0, 22)), 1e-12);
  EXPECT_LT(MaxAbsDiff(u.trans, s.trans), 1e-12);
  EXPECT_LT(MaxAbsDiff(u.pose_body, s.pose_body), 1e-10);
  // Default dtype float32.
  EXPECT_EQ(StateFromSequence(s, model).scalar_type(), torch::kFloat32);
}

}  // namespace
}  // namespace mdvae
