// End-to-end check that the model, the loss and Adamax learn together: a tiny
// Motion-DVAE overfits a few smooth windows (sinusoids of different
// frequencies and phases), the loss falling at least tenfold.
#include <gtest/gtest.h>

#include "prior/adamax.h"
#include "prior/dvae_loss.h"
#include "prior/motion_dvae.h"
#include "prior/internal/training_schedule.h"
#include "prior_test_util.h"

namespace mdvae {
namespace {

torch::Tensor SmoothWindows(int64_t B, int64_t frames, int64_t D) {
  auto t = torch::arange(frames, torch::kFloat).view({1, frames, 1}) / 10.0;
  auto b = torch::arange(B, torch::kFloat).view({B, 1, 1});
  auto d = torch::arange(D, torch::kFloat).view({1, 1, D});
  return 3.0 * torch::sin((1.0 + 0.3 * d) * t + 0.7 * b + 0.4 * d);
}

TEST(MotionDvaeTraining, OverfitsAFewSmoothWindows) {
  torch::manual_seed(0);
  DvaeConfig c = prior_test::TinyConfig(6);
  c.window = 10;
  c.lstm_hidden = 32;
  MotionDvae model(c);
  const auto windows = SmoothWindows(4, c.window + 1, c.state_dim);
  Adamax opt(model->parameters(), AdamaxOptions(1e-2));
  const int steps = 150;
  double first = 0, last = 0;
  for (int step = 0; step < steps; ++step) {
    DvaeLossOptions o;
    o.kl_weight = KlAnnealingWeight(step, steps);
    const DvaeOutput out = model->Forward(windows, /*sample=*/true);
    const DvaeLossTerms loss = DvaeLoss(out, windows, o);
    opt.zero_grad();
    loss.total.backward();
    opt.step();
    if (step == 0) first = loss.total.item<double>();
    if (step >= steps - 10) last += loss.total.item<double>() / 10;
  }
  // Evaluation pass (posterior means) with the full KL weight.
  torch::NoGradGuard g;
  DvaeLossOptions o;
  const DvaeLossTerms eval = DvaeLoss(model->Forward(windows, false), windows, o);
  RecordProperty("first_loss", std::to_string(first));
  RecordProperty("last_loss", std::to_string(last));
  RecordProperty("eval_loss", std::to_string(eval.total.item<double>()));
  EXPECT_LT(last, first / 10) << "first " << first << " last " << last;
  EXPECT_LT(eval.total.item<double>(), first / 10) << "eval " << eval.total.item<double>();
}

}  // namespace
}  // namespace mdvae
