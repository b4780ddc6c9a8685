#include "prior/prior_motion_sampler.h"

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include "common/error.h"
#include "motion/canonical_frame.h"
#include "motion/motion_state.h"
#include "prior/prior_test_util.h"

namespace mdvae {
namespace {

using prior_test::TinyConfig;

// A state [1,D] with small random rotations and joints whose lowest foot joint is at `floor_z`.
torch::Tensor SamplerStartState(double floor_z) {
  torch::manual_seed(11);
  auto joints = torch::randn({1, 22, 3}, torch::kFloat64) * 0.1;
  joints.select(2, 2) += 1.0;  // everything near 1 m high
  for (int64_t foot : kFootJoints) joints[0][foot][2] = floor_z + 0.02 * static_cast<double>(foot % 3 - 1);
  return PackState(torch::randn({1, 3}, torch::kFloat64) * 0.3, torch::randn({1, 63}, torch::kFloat64) * 0.1,
                   torch::tensor({{0.1, -0.2, 0.9}}, torch::kFloat64), joints)
      .to(torch::kFloat32);
}

// Joints [F,22,3] at 1 m with the foot joints of frame t at heights[t] (the lowest of the four).
torch::Tensor JointsWithLowestFoot(const std::vector<double>& heights) {
  auto j = torch::ones({static_cast<int64_t>(heights.size()), 22, 3}, torch::kFloat64);
  for (size_t t = 0; t < heights.size(); ++t) {
    for (int64_t foot : kFootJoints) j[t][foot][2] = heights[t] + 0.5;
    j[t][kFootJoints[t % 4]][2] = heights[t];
  }
  return j;
}

TEST(PriorMotionSampler, FloorDistanceIsTheMeanAbsoluteHeightOfTheLowestFootAboveTheFloor) {
  // Lowest foot at 0.1, -0.2, 0.0, 0.3 m over a floor at 0.1: |0| + |-0.3| + |-0.1| + |0.2| = 0.6 / 4.
  EXPECT_NEAR(FloorDistance(JointsWithLowestFoot({0.1, -0.2, 0.0, 0.3}), 0.1), 0.15, 1e-12);
  // Joints other than the feet do not count, however low.
  auto j = JointsWithLowestFoot({0.0, 0.0});
  j.select(1, 0).select(1, 2).fill_(-5.0);
  EXPECT_NEAR(FloorDistance(j, 0.0), 0.0, 1e-12);
}

TEST(PriorMotionSampler, ClosestToFloorPicksTheLeastDistanceAndTheFirstOfTies) {
  // Heights exact in binary, so that the two 0.25 m draws tie exactly.
  const auto sinking = JointsWithLowestFoot({0.0, -0.5, -1.0});   // 0.5
  const auto floating = JointsWithLowestFoot({0.0, 0.25, 0.5});   // 0.25
  const auto on_floor = JointsWithLowestFoot({0.0, 0.0, -0.75});  // 0.25
  EXPECT_EQ(ClosestToFloor(torch::stack({sinking, floating, on_floor}), 0.0), 1);
  EXPECT_EQ(ClosestToFloor(torch::stack({sinking, on_floor, floating}), 0.0), 1);
  EXPECT_EQ(ClosestToFloor(torch::stack({sinking, sinking}), 0.0), 0);
  try {
    ClosestToFloor(sinking, 0.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "prior sampler: candidate joints must be [K,F,22,3], got [3, 22, 3]");
  }
}

TEST(PriorMotionSampler, OneCandidateIsThePriorRolledOutWindowByWindow) {
  torch::manual_seed(5);
  const DvaeConfig c = TinyConfig(static_cast<int>(StateLayout::kDim));
  MotionDvae model(c);
  const auto x0 = SamplerStartState(0.0);
  PriorMotionSamplerOptions options;
  options.frames = 2 * c.window + 4;  // two whole windows and a part
  const auto x = SampleMotionFromPrior(model, x0, options, at::detail::createCPUGenerator(9));
  ASSERT_EQ(x.sizes(), (std::vector<int64_t>{options.frames, StateLayout::kDim}));
  EXPECT_TRUE(torch::equal(x.slice(0, 0, 1), x0));

  // The same chain by hand: each window starts from the last frame drawn, canonicalised.
  torch::NoGradGuard no_grad;
  auto rng = at::detail::createCPUGenerator(9);
  std::vector<torch::Tensor> expected{x0};
  for (int64_t have = 1; have < options.frames;) {
    const CanonicalState s = CanonicalizeState(expected.back().slice(0, -1));
    const int64_t steps = std::min<int64_t>(c.window, options.frames - have);
    const PriorRollout r = model->SamplePrior(s.x, steps, rng);
    expected.push_back(TransformState(s.transform.Inverse(), r.decoded.mu_x[0]));
    have += steps;
  }
  EXPECT_TRUE(torch::allclose(x, torch::cat(expected, 0), 1e-5, 1e-6));
}

TEST(PriorMotionSampler, ManyCandidatesKeepTheDrawClosestToTheFloorInEachWindow) {
  torch::manual_seed(5);
  const DvaeConfig c = TinyConfig(static_cast<int>(StateLayout::kDim));
  MotionDvae model(c);
  const double floor_z = -0.05;
  const auto x0 = SamplerStartState(floor_z);
  PriorMotionSamplerOptions options;
  options.frames = 3 * c.window + 1;
  options.candidates = 5;
  PriorMotionSamplerSummary summary;
  const auto x = SampleMotionFromPrior(model, x0, options, at::detail::createCPUGenerator(2), &summary);
  ASSERT_EQ(summary.windows, 3);
  ASSERT_EQ(summary.kept_floor_distance_m.size(), 3u);
  const auto joints = UnpackState(x.to(torch::kFloat64)).joints;
  for (int64_t w = 0; w < 3; ++w) {
    // The kept draw is what the motion holds, and no farther from the floor than the average draw.
    EXPECT_NEAR(summary.kept_floor_distance_m[w], FloorDistance(joints.slice(0, 1 + w * c.window, 1 + (w + 1) * c.window), floor_z),
                1e-5);
    EXPECT_LE(summary.kept_floor_distance_m[w], summary.mean_floor_distance_m[w] + 1e-12);
  }
  // An untrained decoder's draws differ, so some window had a real choice.
  double gain = 0.0;
  for (int64_t w = 0; w < 3; ++w) gain += summary.mean_floor_distance_m[w] - summary.kept_floor_distance_m[w];
  EXPECT_GT(gain, 0.0);
}

TEST(PriorMotionSampler, BadOptionsAreErrors) {
  const DvaeConfig c = TinyConfig(static_cast<int>(StateLayout::kDim));
  MotionDvae model(c);
  const auto x0 = SamplerStartState(0.0);
  auto expect_error = [&](PriorMotionSamplerOptions o, const torch::Tensor& start, const char* message) {
    try {
      SampleMotionFromPrior(model, start, o, at::detail::createCPUGenerator(1));
      FAIL() << message;
    } catch (const Error& e) {
      EXPECT_STREQ(e.what(), message);
    }
  };
  PriorMotionSamplerOptions o;
  o.frames = 1;
  expect_error(o, x0, "prior sampler: frames must be >= 2, got 1");
  o.frames = 10;
  o.candidates = 0;
  expect_error(o, x0, "prior sampler: candidates must be >= 1, got 0");
  o.candidates = 1;
  expect_error(o, x0.expand({2, StateLayout::kDim}), "prior sampler: x0 must be [1,201], got [2, 201]");
}

}  // namespace
}  // namespace mdvae
