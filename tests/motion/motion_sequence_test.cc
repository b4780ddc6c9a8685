#include "motion/motion_sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>

#include "io_torch/npy_tensor.h"
#include "motion_test_helpers.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;
using testing::RandomSequence;


NpyArray Scalar(double v) { return NpyArray::FromTensor(torch::tensor(v, kF64)); }

NpyArray ScalarInt(int64_t v) {
  NpyArray a;
  a.dtype = DType::kInt64;
  a.shape = {};
  a.data.resize(8);
  std::memcpy(a.data.data(), &v, 8);
  return a;
}

NpyArray BytesText(const std::string& s) {
  NpyArray a;
  a.dtype = DType::kBytes;
  a.shape = {};
  a.text = s;
  return a;
}

std::string Save(const Npz& npz, const std::string& name) {
  const std::string path = testing::TempDir() + "/" + name;
  WriteNpz(path, npz);
  return path;
}

// An AMASS SMPL-H file as released: poses N x 156, betas (16), mocap_framerate, '<U' gender.
Npz SmplhNpz(const MotionSequence& s) {
  Npz npz;
  npz.Set("poses", torch::cat({s.root_orient, s.pose_body, s.pose_hand}, 1));
  npz.Set("trans", s.trans);
  npz.Set("betas", s.betas);
  npz.Set("gender", NpyArray::FromString(s.gender));
  npz.Set("mocap_framerate", Scalar(s.fps));
  npz.Set("dmpls", torch::zeros({s.num_frames(), 8}, kF64));
  return npz;
}

void ExpectSameMotion(const MotionSequence& a, const MotionSequence& b) {
  EXPECT_TRUE(torch::equal(a.root_orient, b.root_orient));
  EXPECT_TRUE(torch::equal(a.pose_body, b.pose_body));
  EXPECT_TRUE(torch::equal(a.trans, b.trans));
  ASSERT_EQ(a.has_hands(), b.has_hands());
  if (a.has_hands()) {
    EXPECT_TRUE(torch::equal(a.pose_hand, b.pose_hand));
  }
}

TEST(ReadAmassTest, SmplhPosesFloat64) {
  const MotionSequence s = RandomSequence(7, 120.0, 90, 1, 16);
  const MotionSequence r = ReadAmass(Save(SmplhNpz(s), "smplh.npz"));
  EXPECT_EQ(r.num_frames(), 7);
  ExpectSameMotion(r, s);
  EXPECT_EQ(r.pose_hand.size(1), 90);
  EXPECT_TRUE(torch::equal(r.betas, s.betas));
  EXPECT_EQ(r.fps, 120.0);
  EXPECT_EQ(r.gender, "female");
  EXPECT_EQ(r.root_orient.scalar_type(), torch::kFloat64);
}

TEST(ReadAmassTest, SmplPosesFloat32With2dBetasIntFrameRateAndBytesGender) {
  const MotionSequence s = RandomSequence(5, 60.0, 6, 2, 10);
  Npz npz;
  npz.Set("poses", torch::cat({s.root_orient, s.pose_body, s.pose_hand}, 1).to(torch::kFloat32));
  npz.Set("trans", s.trans.to(torch::kFloat32));
  npz.Set("betas", s.betas.reshape({1, 10}).to(torch::kFloat32));
  npz.Set("mocap_frame_rate", ScalarInt(60));
  npz.Set("gender", BytesText("male"));
  const MotionSequence r = ReadAmass(Save(npz, "smpl.npz"));
  EXPECT_EQ(r.root_orient.scalar_type(), torch::kFloat64);
  EXPECT_EQ(r.pose_hand.size(1), 6);  // SMPL joints 22, 23
  EXPECT_TRUE(torch::equal(r.pose_body, s.pose_body.to(torch::kFloat32).to(torch::kFloat64)));
  EXPECT_TRUE(torch::equal(r.pose_hand, s.pose_hand.to(torch::kFloat32).to(torch::kFloat64)));
  EXPECT_TRUE(torch::equal(r.betas, s.betas.to(torch::kFloat32).to(torch::kFloat64)));
  EXPECT_EQ(r.betas.dim(), 1);
  EXPECT_EQ(r.fps, 60.0);
  EXPECT_EQ(r.gender, "male");
}

TEST(ReadAmassTest, SeparateKeysPerFrameBetasAreAveragedAndFpsKey) {
  MotionSequence s = RandomSequence(4, 30.0, 90, 3, 16);
  Npz npz;
  npz.Set("root_orient", s.root_orient);
  npz.Set("pose_body", s.pose_body);
  npz.Set("pose_hand", s.pose_hand);
  npz.Set("trans", s.trans);
  // Per-frame betas [N,B]: rows 0..3 = base + {-1, 0, 1, 4} -> mean = base + 1.
  const torch::Tensor offsets = torch::tensor({-1.0, 0.0, 1.0, 4.0}, kF64).reshape({4, 1});
  npz.Set("betas", s.betas.reshape({1, 16}) + offsets);
  npz.Set("fps", Scalar(30.0));
  npz.Set("joints", torch::zeros({4, 22, 3}, kF64));  // HuMoR extras are ignored
  const MotionSequence r = ReadAmass(Save(npz, "humor.npz"));
  ExpectSameMotion(r, s);
  EXPECT_LT(testing::MaxAbsDiff(r.betas, s.betas + 1.0), 1e-12);
  EXPECT_EQ(r.fps, 30.0);
  EXPECT_EQ(r.gender, "");
}

TEST(ReadAmassTest, SeparateKeysWithoutHandsOrBetas) {
  MotionSequence s = RandomSequence(3, 30.0, 0, 4);
  Npz npz;
  npz.Set("root_orient", s.root_orient);
  npz.Set("pose_body", s.pose_body);
  npz.Set("trans", s.trans);
  npz.Set("mocap_framerate", Scalar(30.0));
  const MotionSequence r = ReadAmass(Save(npz, "nohands.npz"));
  EXPECT_FALSE(r.has_hands());
  EXPECT_EQ(r.betas.numel(), 0);
}

TEST(ReadAmassTest, NumpyWrittenFileWithObjectGender) {
  // Written by np.savez_compressed (tests/fixtures/make_numpy_fixtures.py): poses[i, j] =
  // (156 i + j) / 100, trans[i, k] = (3 i + k) / 10, betas[b] = b/16 - 0.5, gender object.
  const MotionSequence r =
      ReadAmass(testing::SourceDir() + "/tests/fixtures/npy/amass_object_gender.npz");
  EXPECT_EQ(r.num_frames(), 4);
  EXPECT_EQ(r.gender, "female");
  EXPECT_EQ(r.fps, 120.0);
  EXPECT_DOUBLE_EQ(r.root_orient[2][1].item<double>(), (156.0 * 2 + 1) / 100.0);
  EXPECT_DOUBLE_EQ(r.pose_body[1][0].item<double>(), (156.0 + 3) / 100.0);
  EXPECT_DOUBLE_EQ(r.pose_hand[3][89].item<double>(), (156.0 * 3 + 155) / 100.0);
  EXPECT_DOUBLE_EQ(r.trans[3][2].item<double>(), 1.1);
  EXPECT_DOUBLE_EQ(r.betas[15].item<double>(), 15.0 / 16.0 - 0.5);
}

class BadAmassTest : public ::testing::Test {
 protected:
  void SetUp() override { seq_ = RandomSequence(6, 120.0, 90, 5, 16); }
  MotionSequence seq_;
};

// Expects "<path>: <problem>" for the file written from `npz`.
void ExpectReadError(const Npz& npz, const std::string& name, const std::string& problem) {
  const std::string path = Save(npz, name);
  EXPECT_EQ(ErrorOf([&] { ReadAmass(path); }), path + ": " + problem);
}

TEST_F(BadAmassTest, MissingPoses) {
  Npz npz = SmplhNpz(seq_);
  Npz no_poses;
  for (const std::string& k : npz.Keys()) {
    if (k != "poses") no_poses.Set(k, npz.Get(k));
  }
  ExpectReadError(no_poses, "no_poses.npz",
                  "missing poses (no 'poses', nor 'root_orient' and 'pose_body')");
}

TEST_F(BadAmassTest, FrameCountMismatch) {
  Npz npz = SmplhNpz(seq_);
  npz.Set("trans", seq_.trans.narrow(0, 0, 5));
  ExpectReadError(npz, "mismatch.npz", "'trans' has 5 frames but the poses have 6");
}

TEST_F(BadAmassTest, ZeroFrames) {
  Npz npz = SmplhNpz(seq_);
  npz.Set("poses", torch::zeros({0, 156}, kF64));
  npz.Set("trans", torch::zeros({0, 3}, kF64));
  ExpectReadError(npz, "empty.npz", "the sequence has 0 frames");
}

TEST_F(BadAmassTest, NanInPoses) {
  Npz npz = SmplhNpz(seq_);
  torch::Tensor poses = npz.Tensor("poses");
  poses[3][70] = std::numeric_limits<double>::quiet_NaN();
  npz.Set("poses", poses);
  ExpectReadError(npz, "nan.npz", "non-finite value in 'poses' at frame 3");
}

TEST_F(BadAmassTest, InfInTrans) {
  Npz npz = SmplhNpz(seq_);
  torch::Tensor trans = seq_.trans.clone();
  trans[4][1] = std::numeric_limits<double>::infinity();
  npz.Set("trans", trans);
  ExpectReadError(npz, "inf.npz", "non-finite value in 'trans' at frame 4");
}

TEST_F(BadAmassTest, NonPositiveOrMissingFrameRate) {
  Npz npz = SmplhNpz(seq_);
  npz.Set("mocap_framerate", Scalar(0.0));
  ExpectReadError(npz, "zero_fps.npz", "frame rate 'mocap_framerate' must be positive, got 0");
  npz.Set("mocap_framerate", Scalar(-30.0));
  ExpectReadError(npz, "neg_fps.npz", "frame rate 'mocap_framerate' must be positive, got -30");
  Npz no_rate;
  for (const std::string& k : npz.Keys()) {
    if (k != "mocap_framerate") no_rate.Set(k, npz.Get(k));
  }
  ExpectReadError(no_rate, "no_fps.npz",
                  "missing frame rate (no 'mocap_framerate', 'mocap_frame_rate' or 'fps')");
}

TEST_F(BadAmassTest, WrongPoseWidths) {
  Npz npz = SmplhNpz(seq_);
  npz.Set("poses", torch::zeros({6, 70}, kF64));
  ExpectReadError(npz, "width.npz", "'poses' has 70 columns, expected 72 (SMPL) or 156 (SMPL-H)");
  Npz sep;
  sep.Set("root_orient", seq_.root_orient);
  sep.Set("pose_body", torch::zeros({6, 66}, kF64));
  sep.Set("trans", seq_.trans);
  sep.Set("fps", Scalar(30.0));
  ExpectReadError(sep, "body_width.npz", "'pose_body' has 66 columns, expected 63");
  sep.Set("pose_body", seq_.pose_body);
  sep.Set("pose_hand", torch::zeros({6, 45}, kF64));
  ExpectReadError(sep, "hand_width.npz", "'pose_hand' has 45 columns, expected 90 (SMPL-H) or 6 (SMPL)");
  sep.Set("pose_hand", torch::zeros({6}, kF64));
  ExpectReadError(sep, "hand_1d.npz", "'pose_hand' must be 2-D, got shape [6]");
}

TEST_F(BadAmassTest, MissingFile) {
  const std::string path = testing::TempDir() + "/absent.npz";
  const std::string msg = ErrorOf([&] { ReadAmass(path); });
  EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
}

TEST(WriteAmassTest, RoundTripSmplhWithExtras) {
  const MotionSequence s = RandomSequence(5, 120.0, 90, 6, 16);
  Npz extra;
  extra.Set("dmpls", torch::ones({5, 8}, kF64));
  const std::string path = testing::TempDir() + "/out.npz";
  WriteAmass(path, s, &extra);
  const Npz npz = ReadNpz(path);
  EXPECT_EQ(npz.Get("poses").shape, (std::vector<int64_t>{5, 156}));
  EXPECT_EQ(npz.Get("mocap_framerate").shape, std::vector<int64_t>{});
  EXPECT_TRUE(torch::equal(npz.Tensor("dmpls"), torch::ones({5, 8}, kF64)));
  const MotionSequence r = ReadAmass(path);
  ExpectSameMotion(r, s);
  EXPECT_TRUE(torch::equal(r.betas, s.betas));
  EXPECT_EQ(r.fps, 120.0);
  EXPECT_EQ(r.gender, "female");
}

// Names of the files in `dir`, to check that no temporary is left behind.
std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(WriteAmassTest, SmplWidthAndMissingHands) {
  const std::string dir = testing::TempDir();
  const MotionSequence smpl = RandomSequence(3, 30.0, 6, 7);
  WriteAmass(dir + "/smpl.npz", smpl);
  EXPECT_EQ(ReadNpz(dir + "/smpl.npz").Get("poses").shape, (std::vector<int64_t>{3, 72}));
  ExpectSameMotion(ReadAmass(dir + "/smpl.npz"), smpl);

  const MotionSequence bare = RandomSequence(3, 30.0, 0, 8);
  WriteAmass(dir + "/bare.npz", bare);
  const MotionSequence r = ReadAmass(dir + "/bare.npz");
  EXPECT_EQ(r.pose_hand.size(1), 90);
  EXPECT_EQ(r.pose_hand.abs().max().item<double>(), 0.0);
  EXPECT_EQ(FilesIn(dir), (std::vector<std::string>{"bare.npz", "smpl.npz"}));
}

TEST(WriteAmassTest, RejectsClashingExtrasAndInvalidSequences) {
  const std::string path = testing::TempDir() + "/bad.npz";
  const MotionSequence s = RandomSequence(3, 30.0, 90, 9);
  Npz extra;
  extra.Set("trans", torch::zeros({3, 3}, kF64));
  EXPECT_EQ(ErrorOf([&] { WriteAmass(path, s, &extra); }),
            path + ": extra array 'trans' clashes with a sequence key");
  MotionSequence bad = s;
  bad.fps = 0.0;
  EXPECT_EQ(ErrorOf([&] { WriteAmass(path, bad); }), path + ": frame rate must be positive, got 0");
  bad = s;
  bad.trans = s.trans.narrow(0, 0, 2);
  EXPECT_EQ(ErrorOf([&] { WriteAmass(path, bad); }),
            path + ": 'trans' has shape [2, 3], expected [3,3]");
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(MotionSequenceTest, SliceAndBodyPose) {
  const MotionSequence s = RandomSequence(6, 30.0, 90, 10);
  const MotionSequence w = SliceSequence(s, 2, 5);
  EXPECT_EQ(w.num_frames(), 3);
  EXPECT_TRUE(torch::equal(w.trans, s.trans.narrow(0, 2, 3)));
  EXPECT_TRUE(torch::equal(w.pose_hand, s.pose_hand.narrow(0, 2, 3)));
  const torch::Tensor pose = BodyPose(s, 24);
  EXPECT_EQ(pose.sizes(), (std::vector<int64_t>{6, 24, 3}));
  EXPECT_TRUE(torch::equal(pose.select(1, 0), s.root_orient));
  EXPECT_TRUE(torch::equal(pose.narrow(1, 1, 21).reshape({6, 63}), s.pose_body));
  EXPECT_EQ(pose.narrow(1, 22, 2).abs().max().item<double>(), 0.0);
}

}  // namespace
}  // namespace mdvae
