#include "bodyfit/body_bvh.h"

#include <gtest/gtest.h>

#include "bvh/bvh_forward_kinematics.h"
#include "common/error.h"
#include "kernels/joint_names.h"
#include "fitting/body_skeleton.h"
#include "fitting/synthetic_body.h"
#include "test_support.h"

namespace mdvae {
namespace {

constexpr double kFps = 25.0;

MotionArrays Pose(int64_t frames) {
  MotionArrays p;
  p.root_orient.assign(3 * frames, 0.0);
  p.pose_body.assign(63 * frames, 0.0);
  p.trans.assign(3 * frames, 0.0);
  for (int64_t f = 0; f < frames; ++f) {
    p.root_orient[3 * f + 2] = 0.1 * static_cast<double>(f);  // a turn about world z
    p.pose_body[3 * 3 + 63 * f] = 0.3;                        // left knee (joint 4) bends about x
    p.trans[3 * f] = 0.05 * static_cast<double>(f);
  }
  p.betas = {0.5, -0.2};
  return p;
}

// The BVH's own forward kinematics puts every body joint where the body's does (in centimetres,
// Y up): the writer's rotations and offsets are the body's exactly.
TEST(BodyPoseToBvh, ItsJointsAreTheBodysJoints) {
  const BodySkeleton skeleton = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const MotionArrays pose = Pose(4);
  const BvhClip clip = BodyPoseToBvh(pose, kFps, skeleton);
  EXPECT_DOUBLE_EQ(clip.frame_time, 1.0 / 25.0);
  ASSERT_EQ(clip.frames.rows(), 4);
  const std::array<double, kFitBetas> betas = FitBetasOf(pose.betas);
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas.data());
  for (int64_t f = 0; f < 4; ++f) {
    const BodyFramePose body = PoseBodyFrame(skeleton, rest, pose, f);
    const Eigen::Matrix3Xd positions = BvhPoseAtFrame(clip, static_cast<int>(f)).positions;
    for (int j = 0; j < kFitJoints; ++j) {
      int k = 0;
      for (; k < clip.num_joints(); ++k) {
        if (!clip.joints[k].end_site && clip.joints[k].name == SmplJointNames()[j]) break;
      }
      ASSERT_LT(k, clip.num_joints());
      // BVH (x, y, z) = world (x, z, -y), centimetres.
      const Eigen::Vector3d w = body.position[j];
      const Eigen::Vector3d expected(100 * w.x(), 100 * w.z(), -100 * w.y());
      EXPECT_LT((positions.col(k) - expected).norm(), 1e-6) << SmplJointNames()[j] << " frame " << f;
    }
  }
}

TEST(BodyPoseToBvh, RefusesArraysThatDisagree) {
  const BodySkeleton skeleton = MakeBodySkeleton(testing::SyntheticBodyModelData());
  MotionArrays pose = Pose(3);
  pose.pose_body.pop_back();
  EXPECT_EQ(testing::ErrorOf([&] { BodyPoseToBvh(pose, kFps, skeleton); }),
            "sequence: pose_body has 188 values, 3 frames need 189");
  pose = Pose(3);
  EXPECT_EQ(testing::ErrorOf([&] { BodyPoseToBvh(pose, 0.0, skeleton); }), "sequence: frame rate 0 is not positive");
  pose = Pose(3);
  pose.trans[4] = NAN;
  EXPECT_EQ(testing::ErrorOf([&] { BodyPoseToBvh(pose, kFps, skeleton); }),
            "sequence: trans holds a value that is not finite");
  pose = Pose(3);
  pose.betas[1] = INFINITY;
  EXPECT_EQ(testing::ErrorOf([&] { BodyPoseToBvh(pose, kFps, skeleton); }), "sequence: betas[1] is not finite");
}

}  // namespace
}  // namespace mdvae
