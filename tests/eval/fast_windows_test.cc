// The fastest windows of an evaluation (eval/fast_windows.h): speeds against hand-computed
// ones, the choice over all cases, slicing, and scores of a motion that smooths fast windows.
#include "eval/fast_windows.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <functional>
#include <limits>

#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;
const auto kF64 = torch::TensorOptions().dtype(torch::kFloat64);

// 22 joints moving together along x: position(t) = f(t / fps).
MotionSource Moving(int64_t n, double fps, const std::function<double(double)>& f) {
  torch::Tensor j = torch::zeros({n, 22, 3}, kF64);
  for (int64_t t = 0; t < n; ++t) {
    for (int64_t k = 0; k < 22; ++k) {
      j[t][k][0] = f(static_cast<double>(t) / fps);
      j[t][k][1] = 0.1 * static_cast<double>(k);
    }
  }
  return {j, {}};
}

EvalCase CaseOf(MotionSource gt, std::vector<std::pair<std::string, MotionSource>> rows, double fps) {
  EvalCase c;
  c.name = "take.npz";
  c.fps = fps;
  c.gt = std::move(gt);
  c.rows = std::move(rows);
  c.runtime_s = 1.0;
  return c;
}

TEST(FastWindows, SpeedIsTheMeanJointSpeedOfEachWholeWindow) {
  // 0.5 m/s for the first 30 frames, 2 m/s after; 70 frames -> two whole windows of 30.
  const double fps = 30.0;
  const EvalCase c = CaseOf(Moving(70, fps, [](double s) { return s < 1.0 ? 0.5 * s : 0.5 + 2.0 * (s - 1.0); }),
                            {}, fps);
  const std::vector<EvalWindow> w = CaseWindows(c, 7, 30);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].case_index, 7u);
  EXPECT_EQ(w[0].start, 0);
  EXPECT_NEAR(w[0].gt_speed_m_s, 0.5, 1e-9);
  EXPECT_EQ(w[1].start, 30);
  EXPECT_NEAR(w[1].gt_speed_m_s, 2.0, 1e-9);
}

TEST(FastWindows, MissingJointsAreSkippedAndAnEmptyWindowIsStill) {
  EvalCase c = CaseOf(Moving(6, 10.0, [](double s) { return s; }), {}, 10.0);  // 1 m/s
  c.gt.joints.select(1, 3).fill_(std::numeric_limits<double>::quiet_NaN());  // joint 3 missing
  EXPECT_NEAR(CaseWindows(c, 0, 3)[0].gt_speed_m_s, 1.0, 1e-9);
  c.gt.joints.fill_(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(CaseWindows(c, 0, 3)[0].gt_speed_m_s, 0.0);
}

TEST(FastWindows, TheFastestFractionIsChosenOverAllCasesWithStableTies) {
  std::vector<EvalWindow> w;
  const double speeds[] = {1.0, 5.0, 3.0, 5.0, 2.0, 0.5, 4.0, 0.1, 0.2, 0.3, 0.4};
  for (size_t k = 0; k < 11; ++k) w.push_back({k % 3, static_cast<int64_t>(k) * 30, speeds[k]});
  const std::vector<EvalWindow> top = FastestWindows(w, 0.25);  // ceil(2.75) = 3
  ASSERT_EQ(top.size(), 3u);
  EXPECT_EQ(top[0].gt_speed_m_s, 5.0);  // the tie at 5: case 0 (k = 3) before case 1 (k = 1)
  EXPECT_EQ(top[0].case_index, 0u);
  EXPECT_EQ(top[1].case_index, 1u);
  EXPECT_EQ(top[2].gt_speed_m_s, 4.0);
  EXPECT_EQ(FastestWindows(w, 1.0).size(), 11u);
  EXPECT_EQ(FastestWindows(w, 0.01).size(), 1u);
  EXPECT_TRUE(FastestWindows({}, 0.1).empty());
}

TEST(FastWindows, SliceCutsEveryRowAndDropsTheRuntime) {
  const double fps = 30.0;
  MotionSource pred = Moving(40, fps, [](double s) { return 2.0 * s; });
  pred.params.poses = torch::arange(40 * 66, kF64).reshape({40, 66});
  pred.params.trans = torch::arange(40 * 3, kF64).reshape({40, 3});
  pred.params.betas = torch::ones({2}, kF64);
  const EvalCase c = CaseOf(Moving(40, fps, [](double s) { return s; }), {{"fused joints", pred}}, fps);
  const EvalCase s = SliceEvalCase(c, 10, 20);
  EXPECT_TRUE(torch::equal(s.gt.joints, c.gt.joints.narrow(0, 10, 20)));
  ASSERT_EQ(s.rows.size(), 1u);
  EXPECT_EQ(s.rows[0].first, "fused joints");
  EXPECT_TRUE(torch::equal(s.rows[0].second.params.poses, pred.params.poses.narrow(0, 10, 20)));
  EXPECT_TRUE(torch::equal(s.rows[0].second.params.trans, pred.params.trans.narrow(0, 10, 20)));
  EXPECT_TRUE(torch::equal(s.rows[0].second.params.betas, pred.params.betas));
  EXPECT_TRUE(std::isnan(s.runtime_s));
  EXPECT_EQ(ErrorOf([&] { SliceEvalCase(c, 30, 20); }), "take.npz: window [30, 50) is outside the 40 frames");
}

TEST(FastWindows, AMotionThatSmoothsFastWindowsShowsTooLittleAcceleration) {
  // Ground truth: still for 1 s, then accelerating at 4 m/s^2 (a parabola, which central
  // differences take exactly). The prediction stays still throughout.
  const double fps = 30.0;
  const auto gt = [](double s) { return s < 1.0 ? 0.0 : 0.5 * 4.0 * (s - 1.0) * (s - 1.0); };
  const EvalCase c = CaseOf(Moving(60, fps, gt), {{"fused joints", Moving(60, fps, [](double) { return 0.0; })}}, fps);
  std::vector<EvalWindow> w = CaseWindows(c, 0, 30);
  w = FastestWindows(w, 0.5);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].start, 30);
  FastWindowOptions o;
  o.fraction = 0.5;
  const BodyProvider no_body = []() -> const BodyModel& { throw std::runtime_error("no body needed"); };
  const std::vector<ReportRow> rows = ScoreFastWindows(c, w, o, no_body, {});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].file, "take.npz@30");
  EXPECT_EQ(rows[0].label, "ground truth (fastest 50% windows)");
  EXPECT_EQ(rows[1].label, "fused joints (fastest 50% windows)");
  EXPECT_EQ(rows[1].metrics.frames, 30);
  EXPECT_NEAR(rows[0].metrics.accel_m_s2, 4.0, 1e-6);
  EXPECT_NEAR(rows[1].metrics.accel_m_s2, 0.0, 1e-12);
  EXPECT_NEAR(rows[1].metrics.accel_error_m_s2, 4.0, 1e-6);
}

TEST(FastWindows, BadOptionsAreOneLine) {
  FastWindowOptions o;
  o.fraction = 0.0;
  EXPECT_EQ(ErrorOf([&] { o.Validate("--eval_fast_fraction"); }),
            "--eval_fast_fraction: the fastest windows' fraction must be in (0, 1], got 0");
  o.fraction = 0.1;
  o.frames = 2;
  EXPECT_EQ(ErrorOf([&] { o.Validate("--eval_fast_fraction"); }),
            "--eval_fast_fraction: windows need at least 3 frames for an acceleration, got 2");
  EXPECT_EQ(FastWindowLabel("noisy input", 0.1), "noisy input (fastest 10% windows)");
}

}  // namespace
}  // namespace mdvae
