// ResultArrays' slicing (a long clip's segment cores, runtime/runtime_denoise.h) and its .npz:
// every per-frame field cut to the same rows, empty fields left empty, the clip's own fields
// kept, and bad ranges or lengths refused by name.
#include "runtime/result_arrays.h"

#include <gtest/gtest.h>

#include <numeric>

#include "io/npz.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

std::vector<double> Counting(int64_t n, double start) {
  std::vector<double> v(static_cast<size_t>(n));
  std::iota(v.begin(), v.end(), start);
  return v;
}

ResultArrays FiveFrames() {
  ResultArrays r;
  r.frames = 5;
  r.fps = 60.0;
  r.joints = Counting(5 * 66, 0);
  r.decoded_joints = Counting(5 * 66, 1000);
  r.noise_variance = Counting(5 * 22, 2000);
  r.mask.assign(5 * 22, 1);
  r.mask[3 * 22 + 4] = 0;
  r.motion.root_orient = Counting(5 * 3, 0);
  r.motion.pose_body = Counting(5 * 63, 0);
  r.motion.trans = Counting(5 * 3, 0);
  r.motion.betas = {0.5, -0.5};
  r.runtime_s = 0.25;
  return r;  // decoded_motion and motion_joints not set
}

TEST(ResultArrays, SliceCutsEveryPerFrameFieldToTheSameRows) {
  const ResultArrays r = FiveFrames();
  const ResultArrays s = SliceResultArrays(r, 2, 4);
  EXPECT_EQ(s.frames, 2);
  EXPECT_EQ(s.fps, 60.0);
  EXPECT_EQ(s.joints, Counting(2 * 66, 2 * 66));
  EXPECT_EQ(s.decoded_joints, Counting(2 * 66, 1000 + 2 * 66));
  EXPECT_EQ(s.noise_variance, Counting(2 * 22, 2000 + 2 * 22));
  EXPECT_EQ(s.mask[22 + 4], 0);  // frame 3 of the whole
  EXPECT_EQ(s.motion.pose_body, Counting(2 * 63, 2 * 63));
  EXPECT_EQ(s.motion.betas, r.motion.betas);
  EXPECT_TRUE(s.decoded_motion.empty());
  EXPECT_TRUE(s.motion_joints.empty());
  EXPECT_EQ(s.runtime_s, 0.25);
  EXPECT_EQ(SliceResultArrays(r, 5, 5).frames, 0);
  EXPECT_EQ(ErrorOf([&] { SliceResultArrays(r, 3, 6); }), "result: frames [3, 6) outside its 5 frames");
  EXPECT_EQ(ErrorOf([&] { SliceResultArrays(r, 3, 2); }), "result: frames [3, 2) outside its 5 frames");
}

TEST(ResultArrays, NpzHoldsTheSetFieldsAndRefusesOtherLengths) {
  ResultArrays r = FiveFrames();
  const Npz npz = ResultArraysNpz(r, "out.npz");
  EXPECT_TRUE(npz.Has("poses") && npz.Has("joints") && npz.Has("runtime_s"));
  EXPECT_FALSE(npz.Has("decoded_poses") || npz.Has("motion_joints"));
  EXPECT_EQ(npz.Get("poses").shape, (std::vector<int64_t>{5, 156}));
  r.joints.resize(4 * 66);
  EXPECT_EQ(ErrorOf([&] { ResultArraysNpz(r, "out.npz"); }), "out.npz: result of 5 frames has 5 poses and 4 joint frames");
}

}  // namespace
}  // namespace mdvae
