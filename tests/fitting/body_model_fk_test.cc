// The templated Ceres forward kinematics agrees with BodyModel::Forward (the
// LibTorch body model) on the 22 body joints, for random poses and shapes.
#include <gtest/gtest.h>

#include "fitting/body_skeleton.h"
#include "fitting/body_skeleton_fk.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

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

}  // namespace
}  // namespace mdvae
