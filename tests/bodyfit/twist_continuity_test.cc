#include "bodyfit/internal/twist_continuity.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include "bodyfit/fit_targets.h"
#include "bodyfit/internal/axis_angle.h"
#include "fitting/body_skeleton.h"
#include "fitting/synthetic_body.h"

namespace mdvae {
namespace {

// A smooth clip: every rotation a slow sinusoid (steps well under 0.1 rad per frame).
std::vector<FrameParams> SlowClip(int frames) {
  std::vector<FrameParams> clip(frames);
  for (int f = 0; f < frames; ++f) {
    for (int i = 0; i < kFrameParams; ++i) clip[f][i] = 0.3 * std::sin(0.05 * f + 0.7 * i);
  }
  return clip;
}

// Turns joint j by `a` about its bone to child c and c by the inverse: the null motion of the joints.
void TurnTwist(const BodySkeleton& s, const double* betas, int j, int c, double a, FrameParams* frame) {
  const std::vector<double> rest = SkeletonRestJoints(s, betas);
  const Eigen::Vector3d axis =
      Eigen::Vector3d(rest[3 * c] - rest[3 * j], rest[3 * c + 1] - rest[3 * j + 1], rest[3 * c + 2] - rest[3 * j + 2])
          .normalized();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(a, axis).toRotationMatrix();
  const FrameParams before = *frame;
  WriteAxisAngleNear(AxisAngleMatrix(&before[3 * j]) * turn, &before[3 * j], &(*frame)[3 * j]);
  WriteAxisAngleNear(turn.transpose() * AxisAngleMatrix(&before[3 * c]), &before[3 * c], &(*frame)[3 * c]);
}

double MaxJointDifference(const BodySkeleton& s, const double* betas, const FrameParams& a, const FrameParams& b) {
  const auto ja = FrameJoints(s, betas, a), jb = FrameJoints(s, betas, b);
  double m = 0;
  for (size_t i = 0; i < ja.size(); ++i) m = std::max(m, std::abs(ja[i] - jb[i]));
  return m;
}

double RotationAngle(const double* a, const double* b) {
  const Eigen::Matrix3d d = AxisAngleMatrix(a).transpose() * AxisAngleMatrix(b);
  return std::acos(std::max(-1.0, std::min(1.0, (d.trace() - 1) / 2)));
}

TEST(TwistContinuity, ReSplitsFlippedTwistsBackAndMovesNoJoint) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {0.5, -0.3};
  const std::vector<FrameParams> clip = SlowClip(40);
  // Frames 10-19 flipped on a spine link (6 -> 9) and a knee (4 -> 7): the joints do not move,
  // the local rotations jump by 2.5 rad into the flip and out of it.
  std::vector<FrameParams> flipped = clip;
  for (int f = 10; f < 20; ++f) {
    TurnTwist(s, betas, 6, 9, 2.5, &flipped[f]);
    TurnTwist(s, betas, 4, 7, -2.5, &flipped[f]);
    ASSERT_LT(MaxJointDifference(s, betas, flipped[f], clip[f]), 1e-12);
  }
  ASSERT_GT(RotationAngle(&flipped[9][18], &flipped[10][18]), 2.0);

  TwistContinuitySummary summary;
  ContinueTwists(s, SkeletonRestJoints(s, betas), 0.5, &flipped, &summary);
  EXPECT_GT(summary.resplits, 0);
  for (int f = 0; f < 40; ++f) {
    EXPECT_LT(MaxJointDifference(s, betas, flipped[f], clip[f]), 1e-9) << "frame " << f;
    // Back at the clip's own split, to within what one frame's step (0.015 rad per parameter)
    // lets the nearest split differ from it.
    for (int j : {4, 6, 7, 9}) EXPECT_LT(RotationAngle(&flipped[f][3 * j], &clip[f][3 * j]), 0.05) << f << " " << j;
  }
}

TEST(TwistContinuity, LeavesASmoothClipAsItIs) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  const double betas[kFitBetas] = {};
  const std::vector<FrameParams> clip = SlowClip(30);
  std::vector<FrameParams> out = clip;
  TwistContinuitySummary summary;
  ContinueTwists(s, SkeletonRestJoints(s, betas), 0.2, &out, &summary);
  EXPECT_EQ(summary.resplits, 0);
  for (int f = 0; f < 30; ++f) EXPECT_EQ(out[f], clip[f]);
}

}  // namespace
}  // namespace mdvae
