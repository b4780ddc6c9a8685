// BvhForwardKinematics against positions computed by hand.
#include "bvh/bvh_forward_kinematics.h"

#include <gtest/gtest.h>

#include "bvh/bvh_reader.h"
#include "bvh_test_takes.h"
#include "common/error.h"

namespace mdvae {
namespace {

using testing::TwoJointTake;

void ExpectNear(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-12) << "got " << got.transpose() << ", want "
                                               << want.transpose();
}

// One root at the origin (3 rotation channels in `order`), child offset
// `offset`; one frame with the given channel values.
BvhClip OneBone(const std::string& order, const std::string& values, const std::string& offset) {
  return ParseBvh("HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 " + order + "\n End Site\n {\n"
                  "  OFFSET " + offset + "\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n" + values + "\n",
                  "t.bvh");
}

TEST(BvhForwardKinematicsTest, RootTranslationAndZRotationMoveTheChild) {
  const std::vector<Eigen::Matrix3Xd> p = BvhForwardKinematics(ParseBvh(TwoJointTake(), "t.bvh"));
  ASSERT_EQ(p.size(), 2u);
  ASSERT_EQ(p[0].cols(), 3);
  // Frame 0: root at (10,20,30), Rz(90) maps x -> y and y -> -x.
  ExpectNear(p[0].col(0), {10, 20, 30});
  ExpectNear(p[0].col(1), {10, 21, 30});  // + Rz(90) (1,0,0)
  ExpectNear(p[0].col(2), {8, 21, 30});   // + Rz(90) (0,2,0)
  // Frame 1: rest pose at the origin (position channels replace the OFFSET 0 0 0).
  ExpectNear(p[1].col(1), {1, 0, 0});
  ExpectNear(p[1].col(2), {1, 2, 0});
}

TEST(BvhForwardKinematicsTest, EulerOrderIsTheListedOrder) {
  // All three angles 90 degrees, child offset (1,0,0).
  // ZXY: Rz Rx Ry (1,0,0): Ry -> (0,0,-1), Rx -> (0,1,0), Rz -> (-1,0,0).
  ExpectNear(BvhForwardKinematics(OneBone("Zrotation Xrotation Yrotation", "90 90 90", "1 0 0"))[0].col(1),
             {-1, 0, 0});
  // XYZ: Rx Ry Rz (1,0,0): Rz -> (0,1,0), Ry -> (0,1,0), Rx -> (0,0,1).
  ExpectNear(BvhForwardKinematics(OneBone("Xrotation Yrotation Zrotation", "90 90 90", "1 0 0"))[0].col(1),
             {0, 0, 1});
  // Two channels: Rz(90) Rx(90) (0,1,0) = Rz (0,0,1) = (0,0,1) but
  //               Rx(90) Rz(90) (0,1,0) = Rx (-1,0,0) = (-1,0,0).
  ExpectNear(BvhForwardKinematics(OneBone("Zrotation Xrotation Yrotation", "90 90 0", "0 1 0"))[0].col(1),
             {0, 0, 1});
  ExpectNear(BvhForwardKinematics(OneBone("Xrotation Zrotation Yrotation", "90 90 0", "0 1 0"))[0].col(1),
             {-1, 0, 0});
  // A single 30-degree X rotation of (0,1,0): (0, cos 30, sin 30).
  ExpectNear(BvhForwardKinematics(OneBone("Xrotation Yrotation Zrotation", "30 0 0", "0 1 0"))[0].col(1),
             {0, std::cos(M_PI / 6), std::sin(M_PI / 6)});
}

TEST(BvhForwardKinematicsTest, PoseExposesLocalAndGlobalRotations) {
  const BvhClip clip = ParseBvh(
      testing::Replace(TwoJointTake(), "10 20 30 90 0 0 0 0 0", "10 20 30 90 0 0 0 90 0"), "t.bvh");
  const BvhPose pose = BvhPoseAtFrame(clip, 0);
  Eigen::Matrix3d rz, rx;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_NEAR((pose.local_rotations[0] - rz).norm(), 0, 1e-12);
  EXPECT_NEAR((pose.local_rotations[1] - rx).norm(), 0, 1e-12);
  EXPECT_NEAR((pose.global_rotations[1] - rz * rx).norm(), 0, 1e-12);
  EXPECT_NEAR((pose.global_rotations[2] - rz * rx).norm(), 0, 1e-12);  // End Site: identity local
  ExpectNear(pose.local_translations[0], {10, 20, 30});
  ExpectNear(pose.local_translations[1], {1, 0, 0});
  // End: arm (10,21,30) + Rz Rx (0,2,0) = + Rz (0,0,2) = (10,21,32).
  ExpectNear(pose.positions.col(2), {10, 21, 32});
}

TEST(BvhForwardKinematicsTest, ChannelRotationUsesListedOrder) {
  const std::vector<BvhChannel> zx{BvhChannel::kXposition, BvhChannel::kZrotation,
                                   BvhChannel::kXrotation};
  const double values[] = {5, 90, 90};
  Eigen::Matrix3d rz, rx;
  rz << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  rx << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_NEAR((BvhChannelRotation(zx, values) - rz * rx).norm(), 0, 1e-12);
}

TEST(BvhForwardKinematicsTest, PositionChannelsReplaceTheOffsetOfAnyJoint) {
  // Child with OFFSET (1,0,0) but position channels (0,5,0): it sits at root + (0,5,0).
  // Grandchild has only Yposition: x and z keep the OFFSET (2,_,3), y is 7.
  const std::string text =
      "HIERARCHY\nROOT R\n{\n OFFSET 100 100 100\n CHANNELS 1 Zrotation\n"
      " JOINT C\n {\n  OFFSET 1 0 0\n  CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation\n"
      "  JOINT G\n  {\n   OFFSET 2 9 3\n   CHANNELS 1 Yposition\n   End Site\n   {\n    OFFSET 0 0 0\n   }\n"
      "  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 5 0 0 0 0 7\n";
  const BvhClip clip = ParseBvh(text, "t.bvh");
  const std::vector<Eigen::Matrix3Xd> p = BvhForwardKinematics(clip);
  ExpectNear(p[0].col(0), {100, 100, 100});  // rotation-only root keeps its OFFSET
  ExpectNear(p[0].col(1), {100, 105, 100});
  ExpectNear(p[0].col(2), {102, 112, 103});
  ExpectNear(BvhRestPose(clip).positions.col(2), {103, 109, 103});
}

TEST(BvhForwardKinematicsTest, RestPoseUsesOffsetsOnly) {
  const BvhPose rest = BvhRestPose(ParseBvh(TwoJointTake(), "t.bvh"));
  ExpectNear(rest.positions.col(0), {0, 0, 0});
  ExpectNear(rest.positions.col(1), {1, 0, 0});
  ExpectNear(rest.positions.col(2), {1, 2, 0});
  EXPECT_TRUE(rest.global_rotations[1].isIdentity());
}

TEST(BvhForwardKinematicsTest, RejectsBadFramesAndMisorderedJoints) {
  BvhClip clip = ParseBvh(TwoJointTake(), "t.bvh");
  EXPECT_THROW(BvhPoseAtFrame(clip, 2), Error);
  clip.frames.conservativeResize(2, 8);
  EXPECT_THROW(BvhForwardKinematics(clip), Error);
}

}  // namespace
}  // namespace mdvae
