#include "prior/dvae_loss.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"
#include "prior_test_util.h"

namespace mdvae {
namespace {

using prior_test::FiniteDifferences;

TEST(ReconstructionLoss, SumsOverTimeAndDimsAndAveragesOverBatch) {
  // Item 0: (1-0)^2 + (2-0)^2 = 5; item 1: (0-3)^2 + (0-4)^2 = 25; mean 15.
  const auto mu = torch::tensor({1.0, 2.0, 0.0, 0.0}, torch::kDouble).view({2, 2, 1});
  const auto x = torch::tensor({0.0, 0.0, 3.0, 4.0}, torch::kDouble).view({2, 2, 1});
  EXPECT_DOUBLE_EQ(ReconstructionLoss(mu, x).item<double>(), 15.0);
  EXPECT_THROW(ReconstructionLoss(mu, x.view({2, 1, 2})), Error);
}

TEST(GaussianKl, MatchesHandComputedValues) {
  // Element by element, KL = 0.5 (lp - lq + (e^lq + (mq-mp)^2) / e^lp - 1):
  //  a) mq=1, lq=0, mp=0, lp=0:       0.5 (0 + 2 - 1)            = 0.5
  //  b) mq=0, lq=ln 4, mp=0, lp=0:    0.5 (-ln 4 + 4 - 1)         = 1.5 - ln 2
  //  c) mq=2, lq=0, mp=0, lp=1:       0.5 (1 + 5 / e - 1)         = 2.5 / e
  //  d) equal Gaussians:              0
  // Batch item 0 holds a, b; item 1 holds c, d.
  const auto mq = torch::tensor({1.0, 0.0, 2.0, 0.3}, torch::kDouble).view({2, 1, 2});
  const auto lq = torch::tensor({0.0, std::log(4.0), 0.0, -0.2}, torch::kDouble).view({2, 1, 2});
  const auto mp = torch::tensor({0.0, 0.0, 0.0, 0.3}, torch::kDouble).view({2, 1, 2});
  const auto lp = torch::tensor({0.0, 0.0, 1.0, -0.2}, torch::kDouble).view({2, 1, 2});
  const double item0 = 0.5 + 1.5 - std::log(2.0);
  const double item1 = 2.5 / std::exp(1.0);
  EXPECT_NEAR(GaussianKl(mq, lq, mp, lp).item<double>(), 0.5 * (item0 + item1), 1e-14);
}

TEST(GaussianKl, IsNonNegativeAndZeroOnlyForEqualGaussians) {
  torch::manual_seed(0);
  const auto mq = torch::randn({8, 5, 3}), lq = torch::randn({8, 5, 3});
  EXPECT_NEAR(GaussianKl(mq, lq, mq, lq).item<double>(), 0.0, 1e-6);
  for (int i = 0; i < 5; ++i) {
    const auto kl = GaussianKl(mq, lq, torch::randn({8, 5, 3}), torch::randn({8, 5, 3}));
    EXPECT_GT(kl.item<double>(), 0.0);
  }
}

TEST(GaussianKl, GradientMatchesFiniteDifferences) {
  torch::manual_seed(1);
  std::vector<torch::Tensor> in;
  for (int i = 0; i < 4; ++i) in.push_back(torch::randn({2, 3, 2}, torch::kDouble));
  std::vector<torch::Tensor> leaf;
  for (auto& t : in) leaf.push_back(t.clone().requires_grad_(true));
  GaussianKl(leaf[0], leaf[1], leaf[2], leaf[3]).backward();
  auto f = [&] { return GaussianKl(in[0], in[1], in[2], in[3]).item<double>(); };
  std::vector<int64_t> all(12);
  for (int64_t i = 0; i < 12; ++i) all[i] = i;
  for (int k = 0; k < 4; ++k) {
    const auto fd = FiniteDifferences(f, in[k], all);
    for (int64_t i = 0; i < 12; ++i) {
      EXPECT_NEAR(leaf[k].grad().view({-1})[i].item<double>(), fd[i], 1e-8) << "input " << k;
    }
  }
}

// A stand-in for M_beta: joints [N,1,3] = 2 x, vertices [N,2,3] = (x, x + 1).
BodyPoints FakeBody(const torch::Tensor& states) {
  return {torch::stack({states, states + 1.0}, 1), (2.0 * states).unsqueeze(1)};
}

TEST(SmplRegulariserLoss, SumsSquaredMeshAndJointErrors) {
  // One window of two frames, D = 3. d = mu - x: (1,0,0) and (0,2,0), sum |d|^2 = 5.
  // Joints: |2d|^2 -> 20; vertices: two copies of |d|^2 -> 10. Total 30.
  const auto mu = torch::tensor({1.0, 0.0, 0.0, 0.0, 2.0, 0.0}, torch::kDouble).view({1, 2, 3});
  const auto x = torch::zeros({1, 2, 3}, torch::kDouble);
  EXPECT_DOUBLE_EQ(SmplRegulariserLoss(mu, x, FakeBody).item<double>(), 30.0);
  auto joints_only = [](const torch::Tensor& s) { return BodyPoints{{}, FakeBody(s).joints}; };
  EXPECT_DOUBLE_EQ(SmplRegulariserLoss(mu, x, joints_only).item<double>(), 20.0);
  // Batch average: a second, perfect item halves the loss.
  const auto mu2 = torch::cat({mu, x}, 0), x2 = torch::cat({x, x}, 0);
  EXPECT_DOUBLE_EQ(SmplRegulariserLoss(mu2, x2, FakeBody).item<double>(), 15.0);
}

TEST(DvaeLoss, CombinesNamedTermsWithWeights) {
  torch::manual_seed(2);
  DvaeOutput out;
  out.mu_x = torch::randn({2, 3, 3}, torch::kDouble);
  for (auto* t : {&out.mu_q, &out.logvar_q, &out.mu_p, &out.logvar_p}) {
    *t = torch::randn({2, 3, 4}, torch::kDouble);
  }
  const auto window = torch::randn({2, 4, 3}, torch::kDouble);
  DvaeLossOptions o;
  o.kl_weight = 0.25;
  o.reg_weight = 2.0;
  o.body = FakeBody;
  const DvaeLossTerms t = DvaeLoss(out, window, o);
  const auto x = window.slice(1, 1);
  const double rec = ReconstructionLoss(out.mu_x, x).item<double>();
  const double kl = GaussianKl(out.mu_q, out.logvar_q, out.mu_p, out.logvar_p).item<double>();
  const double reg = SmplRegulariserLoss(out.mu_x, x, FakeBody).item<double>();
  EXPECT_DOUBLE_EQ(t.reconstruction.item<double>(), rec);
  EXPECT_DOUBLE_EQ(t.kl.item<double>(), kl);
  EXPECT_DOUBLE_EQ(t.regulariser.item<double>(), reg);
  EXPECT_NEAR(t.total.item<double>(), rec + 0.25 * kl + 2.0 * reg, 1e-12);
  EXPECT_EQ(t.kl_weight, 0.25);
  o.body = nullptr;
  const DvaeLossTerms u = DvaeLoss(out, window, o);
  EXPECT_EQ(u.regulariser.item<double>(), 0.0);
  EXPECT_NEAR(u.total.item<double>(), rec + 0.25 * kl, 1e-12);
}

}  // namespace
}  // namespace mdvae
