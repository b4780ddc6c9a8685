#include "motion/windows.h"

#include <gtest/gtest.h>

#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "motion_test_helpers.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;
using testing::MaxAbsDiff;
using testing::RandomSequence;


torch::Tensor RandomStates(int64_t n, uint64_t seed) {
  const MotionSequence s = RandomSequence(n, 30.0, 0, seed);
  return PackState(s.root_orient, s.pose_body, s.trans, torch::randn({n, 22, 3}, kF64));
}

TEST(WindowsTest, Starts) {
  EXPECT_EQ(kWindowFrames, 30);
  EXPECT_EQ(kTrainingStride, 10);
  // 31-frame windows in 100 frames: starts 0..69 -> 0, 10, ..., 60.
  EXPECT_EQ(WindowStarts(100, {}), (std::vector<int64_t>{0, 10, 20, 30, 40, 50, 60}));
  WindowOptions cover;
  cover.cover_end = true;
  EXPECT_EQ(WindowStarts(100, cover), (std::vector<int64_t>{0, 10, 20, 30, 40, 50, 60, 69}));
  EXPECT_EQ(WindowStarts(91, cover), (std::vector<int64_t>{0, 10, 20, 30, 40, 50, 60}));
  EXPECT_EQ(WindowStarts(31, {}), (std::vector<int64_t>{0}));
  EXPECT_TRUE(WindowStarts(30, cover).empty());
  WindowOptions bad;
  bad.stride = 0;
  EXPECT_EQ(ErrorOf([&] { WindowStarts(100, bad); }), "windows: stride must be >= 1, got 0");
  bad = {};
  bad.frames = 0;
  EXPECT_EQ(ErrorOf([&] { WindowStarts(100, bad); }), "windows: window length T must be >= 1, got 0");
}

TEST(WindowsTest, CrossFadeWeightsSumToOneInTheOverlap) {
  // Windows of 31 frames at 0 and 20 overlap on frames 20..30 (11 frames).
  const torch::Tensor w = CrossFadeWeights({0, 20}, 31);
  for (int64_t j = 0; j < 11; ++j) {
    EXPECT_DOUBLE_EQ(w[1][j].item<double>(), (j + 1) / 12.0);
    EXPECT_DOUBLE_EQ(w[0][20 + j].item<double>(), (11 - j) / 12.0);
  }
  EXPECT_EQ(w[0].narrow(0, 0, 20).min().item<double>(), 1.0);
  EXPECT_EQ(w[1].narrow(0, 11, 20).min().item<double>(), 1.0);
}

TEST(WindowsTest, StitchCrossFadesDisagreeingWindows) {
  // Window k holds the constant k: frame 20 + j of the blend is (j + 1) / 12.
  const torch::Tensor values = torch::stack({torch::zeros({31, 2}, kF64), torch::ones({31, 2}, kF64)});
  const torch::Tensor out = StitchWindows(values, {0, 20}, 51);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{51, 2}));
  EXPECT_EQ(out[19][0].item<double>(), 0.0);
  EXPECT_DOUBLE_EQ(out[20][1].item<double>(), 1.0 / 12.0);
  EXPECT_DOUBLE_EQ(out[25][0].item<double>(), 0.5);
  EXPECT_DOUBLE_EQ(out[30][0].item<double>(), 11.0 / 12.0);
  EXPECT_EQ(out[31][0].item<double>(), 1.0);
}

TEST(WindowsTest, StitchErrors) {
  const torch::Tensor one = torch::zeros({1, 31, 3}, kF64);
  EXPECT_EQ(ErrorOf([&] { StitchWindows(one, {0}, 40); }), "stitch: frame 31 is covered by no window");
  EXPECT_EQ(ErrorOf([&] { StitchWindows(one, {10}, 20); }),
            "stitch: window 0 (frames 10..40) runs past the 20 frames");
  EXPECT_EQ(ErrorOf([&] { StitchWindows(one, {0, 5}, 40); }),
            "stitch: values must be [W, L, ...] with W = 2 windows");
}

TEST(WindowsTest, StateWindowsAreEachCanonicalAndStitchBackToTheSequence) {
  const torch::Tensor x = RandomStates(75, 41);
  WindowOptions options;
  options.cover_end = true;
  const StateWindows w = MakeStateWindows(x, options);
  EXPECT_EQ(w.starts, (std::vector<int64_t>{0, 10, 20, 30, 40, 44}));
  ASSERT_EQ(w.x.sizes(), (std::vector<int64_t>{6, 31, 201}));
  ASSERT_EQ(w.transforms.size(), 6u);
  for (int64_t k = 0; k < 6; ++k) {
    const UnpackedState first = UnpackState(w.x[k][0]);
    EXPECT_LT(first.joints[0].narrow(0, 0, 2).abs().max().item<double>(), 1e-12);  // pelvis x=y=0
    const torch::Tensor forward = first.root_orient_mat.select(1, 2);
    EXPECT_LT(std::abs(forward[0].item<double>()), 1e-12);
    EXPECT_GT(forward[1].item<double>(), 0.0);
  }
  const torch::Tensor back = StitchStateWindows(w.x, w.starts, w.transforms, 75);
  EXPECT_LT(MaxAbsDiff(back, x), 1e-10);
  // Plain values cut from the sequence itself stitch back to it.
  std::vector<torch::Tensor> cuts;
  for (int64_t s : w.starts) cuts.push_back(x.narrow(0, s, 31));
  EXPECT_LT(MaxAbsDiff(StitchWindows(torch::stack(cuts), w.starts, 75), x), 1e-12);
}

TEST(WindowsTest, FrameTransformsSetTheCanonicalFrames) {
  const torch::Tensor x = RandomStates(40, 43), reference = RandomStates(40, 44);
  WindowOptions options;
  options.cover_end = true;
  const StateWindows own = MakeStateWindows(reference, options);
  const StateWindows w = MakeStateWindows(x, options, CanonicalTransformsOfStates(reference));
  ASSERT_EQ(w.starts, own.starts);
  for (size_t k = 0; k < w.starts.size(); ++k) {
    // The reference's transform, applied to x's frames.
    EXPECT_DOUBLE_EQ(w.transforms[k].yaw, own.transforms[k].yaw);
    for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(w.transforms[k].origin[i], own.transforms[k].origin[i]);
    EXPECT_LT(MaxAbsDiff(w.x[k], TransformState(own.transforms[k], x.narrow(0, w.starts[k], 31))), 1e-12);
  }
  // x's first frames are then not canonical themselves, but the windows still stitch back.
  EXPECT_GT(UnpackState(w.x[0][0]).joints[0].narrow(0, 0, 2).abs().max().item<double>(), 1e-3);
  EXPECT_LT(MaxAbsDiff(StitchStateWindows(w.x, w.starts, w.transforms, 40), x), 1e-10);
  EXPECT_EQ(ErrorOf([&] { MakeStateWindows(x, options, CanonicalTransformsOfStates(reference.narrow(0, 0, 39))); }),
            "windows: 39 frame transforms for 40 states");
}

TEST(WindowsTest, SequenceWindows) {
  const torch::Tensor rest_pelvis = torch::tensor({0.0, 0.1, 0.9}, kF64);
  const MotionSequence s = RandomSequence(52, 30.0, 90, 42);
  const std::vector<SequenceWindow> w = MakeSequenceWindows(s, rest_pelvis);
  ASSERT_EQ(w.size(), 3u);  // starts 0, 10, 20
  for (const SequenceWindow& win : w) {
    EXPECT_EQ(win.seq.num_frames(), 31);
    const torch::Tensor pelvis0 = win.seq.trans[0] + rest_pelvis;
    EXPECT_LT(pelvis0.narrow(0, 0, 2).abs().max().item<double>(), 1e-12);
    EXPECT_TRUE(torch::equal(win.seq.pose_body, s.pose_body.narrow(0, win.start, 31)));
    const MotionSequence back = TransformSequence(win.transform.Inverse(), win.seq, rest_pelvis);
    EXPECT_LT(MaxAbsDiff(back.trans, s.trans.narrow(0, win.start, 31)), 1e-12);
  }
  EXPECT_EQ(w[2].start, 20);
  EXPECT_TRUE(MakeStateWindows(RandomStates(20, 43)).starts.empty());
}

}  // namespace
}  // namespace mdvae
