#include "prior/body_regulariser.h"

#include <gtest/gtest.h>

#include "motion/motion_state.h"
#include "motion/motion_test_helpers.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

TEST(BodyRegulariserTest, ReducedModelPosesTheChosenVerticesExactly) {
  // A 24-joint model with 60 vertices, random skinning and pose blend shapes.
  BodyModelData d = testing::TinyBodyModelData();
  torch::manual_seed(4);
  const int64_t V = 60, J = 24;
    d.v_template = torch::randn({V, 3}, kF64) * 0.3;
  d.shapedirs = torch::randn({V, 3, 4}, kF64) * 0.01;
  d.posedirs = torch::randn({V, 3, 9 * (J - 1)}, kF64) * 0.01;
  d.j_regressor = torch::softmax(torch::randn({J, V}, kF64), 1);
  d.weights = torch::softmax(torch::randn({V, J}, kF64) * 3, 1);
  d.faces = torch::zeros({0, 3}, torch::kInt64);
  const StateToBody reg = MakeBodyRegulariser(d, 7, torch::kFloat64);
  const StateToBody joints_only = MakeBodyRegulariser(d, 0, torch::kFloat64);

  const MotionSequence s = testing::RandomSequence(4, 30, 0, 5, 0);
  const BodyModel full(d, torch::kFloat64);
  const auto x = StateFromSequence(s, full, torch::kFloat64);
  const BodyPoints p = reg(x);
  const auto ref = full.Forward(BodyPose(s, J), torch::Tensor(), s.trans, true);
  const auto idx = torch::arange(0, V, 7, torch::kInt64);
  ASSERT_EQ(p.vertices.sizes(), (std::vector<int64_t>{4, idx.numel(), 3}));
  EXPECT_LT(testing::MaxAbsDiff(p.vertices, ref.vertices.index_select(1, idx) * 100), 1e-9);
  EXPECT_LT(testing::MaxAbsDiff(p.joints, ref.joints.narrow(1, 0, 22) * 100), 1e-9);
  const BodyPoints q = joints_only(x);
  EXPECT_FALSE(q.vertices.defined());
  EXPECT_LT(testing::MaxAbsDiff(q.joints, p.joints), 1e-9);
}

}  // namespace
}  // namespace mdvae
