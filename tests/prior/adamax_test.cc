#include "prior/adamax.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "common/error.h"
#include "prior/internal/training_schedule.h"

namespace mdvae {
namespace {

// Kingma & Ba (2015), Alg. 2 with PyTorch's eps placement, written out per element.
struct HandAdamax {
  double lr, b1, b2, eps, wd;
  std::vector<double> theta, m, u;
  int t = 0;
  void Step(const std::vector<double>& grad) {
    ++t;
    for (size_t i = 0; i < theta.size(); ++i) {
      const double g = grad[i] + wd * theta[i];
      m[i] = b1 * m[i] + (1 - b1) * g;
      u[i] = std::max(b2 * u[i], std::fabs(g) + eps);
      theta[i] -= lr / (1 - std::pow(b1, t)) * m[i] / u[i];
    }
  }
};

// Gradient of sum(a * theta^2 + c * theta) at theta: 2 a theta + c.
std::vector<double> Grad(const std::vector<double>& theta) {
  const double a[] = {0.5, -1.0, 2.0, 0.0}, c[] = {1.0, 0.3, -2.0, 0.0};
  std::vector<double> g(theta.size());
  for (size_t i = 0; i < theta.size(); ++i) g[i] = 2 * a[i] * theta[i] + c[i];
  return g;
}

void RunAgainstHand(double wd) {
  const std::vector<double> start{0.7, -1.2, 0.05, 3.0};
  auto p = torch::tensor(start, torch::kDouble).requires_grad_(true);
  Adamax opt({p}, AdamaxOptions(0.01).betas({0.8, 0.95}).eps(1e-3).weight_decay(wd));
  HandAdamax hand{0.01, 0.8, 0.95, 1e-3, wd, start, {0, 0, 0, 0}, {0, 0, 0, 0}};
  const auto a = torch::tensor({0.5, -1.0, 2.0, 0.0}, torch::kDouble);
  const auto c = torch::tensor({1.0, 0.3, -2.0, 0.0}, torch::kDouble);
  for (int step = 0; step < 7; ++step) {
    opt.zero_grad();
    (a * p * p + c * p).sum().backward();
    opt.step();
    hand.Step(Grad(hand.theta));
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(p[i].item<double>(), hand.theta[i], 1e-14) << "step " << step << " i " << i;
    }
  }
  const AdamaxParamState* s = opt.StateOf(p);
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->step(), 7);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s->exp_avg()[i].item<double>(), hand.m[i], 1e-14);
    EXPECT_NEAR(s->exp_inf()[i].item<double>(), hand.u[i], 1e-14);
  }
}

TEST(Adamax, MatchesTheUpdateRuleComputedByHand) { RunAgainstHand(0.0); }
TEST(Adamax, WeightDecayAddsToTheGradient) { RunAgainstHand(0.1); }

TEST(Adamax, FirstStepMovesEachCoordinateByLr) {
  // t = 1: m = (1-b1) g, u = |g| + eps, step = lr/(1-b1) * m/u = lr * g/(|g|+eps).
  auto p = torch::tensor({1.0, -2.0}, torch::kDouble).requires_grad_(true);
  Adamax opt({p}, AdamaxOptions(1e-4));
  p.mutable_grad() = torch::tensor({3.0, -0.5}, torch::kDouble);
  opt.step();
  EXPECT_NEAR(p[0].item<double>(), 1.0 - 1e-4 * 3.0 / (3.0 + 1e-8), 1e-15);
  EXPECT_NEAR(p[1].item<double>(), -2.0 + 1e-4 * 0.5 / (0.5 + 1e-8), 1e-15);
}

TEST(Adamax, DefaultsAreHumorSettings) {
  AdamaxOptions o;
  EXPECT_EQ(o.lr(), 1e-4);
  EXPECT_EQ(std::get<0>(o.betas()), 0.9);
  EXPECT_EQ(std::get<1>(o.betas()), 0.999);
  EXPECT_EQ(o.eps(), 1e-8);
  EXPECT_EQ(o.weight_decay(), 0.0);
  auto p = torch::zeros({1}, torch::requires_grad());
  try {
    Adamax bad({p}, AdamaxOptions(1e-3).betas({1.0, 0.9}));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "Adamax: invalid beta1 1");
  }
}

TEST(Adamax, StateRoundTripsThroughNamedTensors) {
  torch::manual_seed(3);
  torch::nn::Linear net(3, 2);
  net->to(torch::kDouble);
  const auto x = torch::randn({4, 3}, torch::kDouble);
  auto train_step = [&](torch::nn::Linear& n, Adamax& o) {
    o.zero_grad();
    n(x).square().sum().backward();
    o.step();
  };
  Adamax opt(net->parameters(), AdamaxOptions(0.05));
  for (int i = 0; i < 3; ++i) train_step(net, opt);
  const auto exported = opt.ExportState(net->named_parameters(), "optim/");
  ASSERT_EQ(exported.size(), 6u);
  EXPECT_EQ(exported.at("optim/weight.step").item<int64_t>(), 3);

  // A copy of the network with the imported state continues exactly alike.
  torch::nn::Linear copy(3, 2);
  copy->to(torch::kDouble);
  {
    torch::NoGradGuard g;
    copy->weight.copy_(net->weight);
    copy->bias.copy_(net->bias);
  }
  Adamax resumed(copy->parameters(), AdamaxOptions(0.05));
  resumed.ImportState(copy->named_parameters(), exported, "ckpt.npz", "optim/");
  for (int i = 0; i < 2; ++i) {
    train_step(net, opt);
    train_step(copy, resumed);
  }
  EXPECT_TRUE(torch::equal(net->weight, copy->weight));
  EXPECT_TRUE(torch::equal(net->bias, copy->bias));

  auto broken = exported;
  broken["optim/bias.exp_avg"] = torch::zeros({3}, torch::kDouble);
  try {
    resumed.ImportState(copy->named_parameters(), broken, "ckpt.npz", "optim/");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "ckpt.npz: optimiser state of 'optim/bias' has shape [3] but the parameter is [2]");
  }
  broken = exported;
  broken.erase("optim/weight.exp_inf");
  EXPECT_THROW(resumed.ImportState(copy->named_parameters(), broken, "ckpt.npz", "optim/"), Error);
}

TEST(TrainingSchedule, MultiStepScalesMilestonesToTheRunLength) {
  MultiStepSchedule s;
  EXPECT_EQ(s.LearningRate(0), 1e-4);
  EXPECT_EQ(s.LearningRate(49), 1e-4);
  EXPECT_EQ(s.LearningRate(50), 0.5e-4);
  EXPECT_EQ(s.LearningRate(80), 0.25e-4);
  EXPECT_EQ(s.LearningRate(139), 0.25e-4);
  EXPECT_EQ(s.LearningRate(140), 0.125e-4);
  s.total_epochs = 20;
  EXPECT_EQ(s.ScaledMilestones(), (std::vector<int>{5, 8, 14}));
  EXPECT_EQ(s.LearningRate(4), 1e-4);
  EXPECT_EQ(s.LearningRate(5), 0.5e-4);
  EXPECT_EQ(s.LearningRate(19), 0.125e-4);
}

TEST(TrainingSchedule, KlAnnealingIsLinearOverTheFirstQuarter) {
  EXPECT_EQ(KlAnnealingWeight(0.0, 200), 0.0);
  EXPECT_DOUBLE_EQ(KlAnnealingWeight(25.0, 200), 0.5);
  EXPECT_EQ(KlAnnealingWeight(50.0, 200), 1.0);
  EXPECT_EQ(KlAnnealingWeight(120.0, 200), 1.0);
  EXPECT_DOUBLE_EQ(KlAnnealingWeight(1.25, 10), 0.5);  // 10 epochs: anneal over 2.5
}

TEST(TrainingSchedule, SetLearningRateReachesTheOptimizer) {
  auto p = torch::zeros({1}, torch::requires_grad());
  Adamax opt({p});
  SetLearningRate(opt, 0.125);
  EXPECT_EQ(static_cast<AdamaxOptions&>(opt.param_groups()[0].options()).lr(), 0.125);
}

}  // namespace
}  // namespace mdvae
