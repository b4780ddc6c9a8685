#include "denoise/state_joints.h"

#include <gtest/gtest.h>

#include "denoise/denoise_test_util.h"
#include "motion/motion_state.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::SyntheticMotion;
using denoise_test::TinyBody;

// Windows of states [B,L,D] (perturbed: 6D blocks not orthonormal) in float32.
torch::Tensor StateJointsWindows(int64_t B, int64_t L) {
  const auto x = StateFromSequence(SyntheticMotion(B * L), TinyBody(), torch::kFloat32).reshape({B, L, -1});
  torch::manual_seed(31);
  return x + 0.5 * torch::randn_like(x);
}

// The graph path (taken when x requires grad) is the torch reference of the no-grad loops.
torch::Tensor GraphStateJoints(const torch::Tensor& x, const torch::Tensor& betas) {
  return StateJointsCm(TinyBody(), x.detach().clone().requires_grad_(true), betas).detach();
}

TEST(StateJoints, LoopsMatchTheGraphPathForEveryBetasForm) {
  const BodyModel body = TinyBody();
  const auto x = StateJointsWindows(3, 5);
  torch::manual_seed(32);
  const auto per_window = torch::randn({3, body.num_betas()}, torch::kFloat32);
  const std::vector<torch::Tensor> forms{per_window, per_window[1].narrow(0, 0, 6), torch::Tensor(),
                                         torch::zeros({3, 0}, torch::kFloat32)};
  for (size_t k = 0; k < forms.size(); ++k) {
    const auto fast = StateJointsCm(body, x, forms[k]);
    const auto slow = GraphStateJoints(x, forms[k]);
    ASSERT_EQ(fast.sizes(), slow.sizes()) << k;
    EXPECT_EQ(fast.scalar_type(), torch::kFloat32);
    EXPECT_LT((fast - slow).abs().max().item<double>(), 2e-4) << k;  // cm, float32 rounding
  }
  // The betas reach the result (per window rows are not mixed up).
  const auto swapped = StateJointsCm(body, x, per_window.flip(0));
  EXPECT_GT((swapped - StateJointsCm(body, x, per_window)).abs().max().item<double>(), 0.1);
}

TEST(StateJoints, Float64StatesAndOneFrame) {
  const BodyModel body = TinyBody();
  const auto x = StateJointsWindows(2, 3).to(torch::kFloat64);
  const auto fast = StateJointsCm(body, x[1][2], torch::Tensor());
  EXPECT_EQ(fast.sizes(), torch::IntArrayRef({66}));
  EXPECT_EQ(fast.scalar_type(), torch::kFloat64);
  EXPECT_LT((fast - GraphStateJoints(x[1][2], torch::Tensor())).abs().max().item<double>(), 2e-4);
}

}  // namespace
}  // namespace mdvae
