#include "bodyfit/body_skeleton_fk.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "fitting/body_skeleton.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"
#include "fitting/synthetic_body.h"

namespace mdvae {
namespace {

TEST(BodySkeletonFk, RestPoseGivesRestJointsPlusTranslation) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  double betas[kFitBetas] = {0.5, -1.0};
  double pose[kPoseParams] = {};
  const double trans[3] = {0.1, -0.2, 0.3};
  double joints[kFitJoints * 3];
  BodySkeletonForward(s, betas, pose, trans, joints);
  const std::vector<double> rest = SkeletonRestJoints(s, betas);
  for (int i = 0; i < kFitJoints * 3; ++i) EXPECT_NEAR(joints[i], rest[i] + trans[i % 3], 1e-12);
}

TEST(BodySkeletonFk, RootTurnRotatesAboutThePelvis) {
  // 90 degrees about x: the model's y axis becomes world z (the AMASS turn).
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  double betas[kFitBetas] = {};
  double pose[kPoseParams] = {M_PI / 2, 0, 0};
  const double trans[3] = {0, 0, 0};
  double joints[kFitJoints * 3];
  BodySkeletonForward(s, betas, pose, trans, joints);
  const auto& t = s.joint_template;
  // neck (12) relative to the pelvis: (dx, dy, dz) -> (dx, -dz, dy).
  EXPECT_NEAR(joints[36] - joints[0], t[36] - t[0], 1e-12);
  EXPECT_NEAR(joints[37] - joints[1], -(t[38] - t[2]), 1e-12);
  EXPECT_NEAR(joints[38] - joints[2], t[37] - t[1], 1e-12);
  EXPECT_NEAR(joints[1], t[1], 1e-12);  // the root itself does not move
}

TEST(BodySkeletonFk, KneeBendMovesOnlyTheShinAndFoot) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  double betas[kFitBetas] = {};
  double pose[kPoseParams] = {};
  pose[3 * 4 + 0] = M_PI / 2;  // left knee, about x
  const double trans[3] = {0, 0, 0};
  double joints[kFitJoints * 3];
  BodySkeletonForward(s, betas, pose, trans, joints);
  const auto& t = s.joint_template;
  for (int j : {0, 1, 2, 4, 5, 8, 11, 15}) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(joints[3 * j + k], t[3 * j + k], 1e-12) << j;
  }
  // ankle (7) offset from the knee (4) rotated: (dx,dy,dz) -> (dx,-dz,dy)
  EXPECT_NEAR(joints[21] - joints[12], t[21] - t[12], 1e-12);
  EXPECT_NEAR(joints[22] - joints[13], -(t[23] - t[14]), 1e-12);
  EXPECT_NEAR(joints[23] - joints[14], t[22] - t[13], 1e-12);
}

TEST(BodySkeletonFk, JetDerivativesMatchFiniteDifferences) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 0.4);
  double x[kFrameParams + kFitBetas];
  for (double& v : x) v = g(rng);
  using J = ceres::Jet<double, kFrameParams + kFitBetas>;
  J xj[kFrameParams + kFitBetas];
  for (int i = 0; i < kFrameParams + kFitBetas; ++i) xj[i] = J(x[i], i);
  J out[kFitJoints * 3];
  BodySkeletonForward(s, xj + kFrameParams, xj, xj + kPoseParams, out);
  const double h = 1e-6;
  for (int i = 0; i < kFrameParams + kFitBetas; i += 7) {
    double xp[kFrameParams + kFitBetas], xm[kFrameParams + kFitBetas];
    std::copy(x, x + kFrameParams + kFitBetas, xp);
    std::copy(x, x + kFrameParams + kFitBetas, xm);
    xp[i] += h;
    xm[i] -= h;
    double jp[kFitJoints * 3], jm[kFitJoints * 3];
    BodySkeletonForward(s, xp + kFrameParams, xp, xp + kPoseParams, jp);
    BodySkeletonForward(s, xm + kFrameParams, xm, xm + kPoseParams, jm);
    for (int k = 0; k < kFitJoints * 3; ++k) {
      EXPECT_NEAR(out[k].v[i], (jp[k] - jm[k]) / (2 * h), 1e-6) << "param " << i << " out " << k;
    }
  }
}

// The templated FK agrees with BodyModel::Forward (LibTorch) on the 22 body joints.
TEST(BodySkeletonFk, MatchesBodyModelForwardJoints) {
  const BodyModelData data = MakeOpenBody();
  const BodyModel model(data, torch::kFloat64);
  for (const BodySkeleton& s :
       {MakeBodySkeleton(data),
        MakeBodySkeleton(model.joint_template(), model.joint_shapedirs(), model.parents())}) {
    ASSERT_EQ(s.model_num_betas, model.num_betas());
    torch::manual_seed(1);
    const int64_t batch = 4;
    const torch::Tensor pose = 0.6 * torch::randn({batch, model.num_joints(), 3}, torch::kFloat64);
    const torch::Tensor betas = torch::randn({batch, model.num_betas()}, torch::kFloat64);
    const torch::Tensor trans = torch::randn({batch, 3}, torch::kFloat64);
    const torch::Tensor joints = model.Forward(pose, betas, trans, /*with_vertices=*/false).joints;
    for (int64_t b = 0; b < batch; ++b) {
      double p[kPoseParams], beta[kFitBetas] = {}, t[3], out[kFitJoints * 3];
      for (int i = 0; i < kPoseParams; ++i) p[i] = pose[b].flatten()[i].item<double>();
      for (int i = 0; i < std::min<int64_t>(kFitBetas, model.num_betas()); ++i) {
        beta[i] = betas[b][i].item<double>();
      }
      for (int k = 0; k < 3; ++k) t[k] = trans[b][k].item<double>();
      BodySkeletonForward(s, beta, p, t, out);
      for (int j = 0; j < kFitJoints; ++j) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(out[3 * j + k], joints[b][j][k].item<double>(), 1e-9) << "joint " << j;
        }
      }
    }
  }
}

TEST(BodySkeleton, RejectsABadTree) {
  BodyModelData d = testing::SyntheticBodyModelData();
  d.parents[5] = 7;  // a parent after its child
  EXPECT_THROW(MakeBodySkeleton(d), Error);
}

}  // namespace
}  // namespace mdvae
