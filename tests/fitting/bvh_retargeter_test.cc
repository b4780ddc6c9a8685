#include "fitting/bvh_retargeter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <tuple>

#include "bvh/bvh_clip.h"
#include "bvh/bvh_skeleton_guess.h"
#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "kernels/joint_names.h"
#include "smpl/open_body.h"
#include "test_support.h"
#include "fitting/body_skeleton.h"

namespace mdvae {
namespace {

// A BVH take of the body's own skeleton (SMPL joint names, centimetres, y up):
// offsets are the rest offsets for `betas`, rotations smooth random ZXY Euler
// angles. Its joints are exactly reachable by the body, so the fit must find them.
BvhClip BodyOwnTake(const BodySkeleton& s, const double* betas, int frames) {
  const std::vector<double> rest = SkeletonRestJoints(s, betas);
  BvhClip clip;
  clip.frame_time = 1.0 / 30.0;
  const auto& names = SmplJointNames();
  for (int j = 0; j < kFitJoints; ++j) {
    BvhJoint joint;
    joint.name = names[j];
    joint.parent = s.parents[j];
    for (int k = 0; k < 3; ++k) {
      joint.offset[k] = 100.0 * (j == 0 ? rest[k] : rest[3 * j + k] - rest[3 * joint.parent + k]);
    }
    if (j == 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    for (auto c : {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation}) {
      joint.channels.push_back(c);
    }
    clip.joints.push_back(joint);
  }
  clip.frames = Eigen::MatrixXd::Zero(frames, 3 + 3 * kFitJoints);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 30.0;
    clip.frames(f, 0) = 50.0 * t;
    clip.frames(f, 1) = 95.0 + 2.0 * std::sin(6 * t);
    clip.frames(f, 2) = 10.0 * std::sin(t);
    for (int c = 3; c < clip.frames.cols(); ++c) {
      const double amp = c < 6 ? 25.0 : 15.0;  // degrees
      clip.frames(f, c) = amp * std::sin((0.7 + 0.13 * c) * t + 0.5 * c);
    }
  }
  return clip;
}

TEST(BvhRetargeter, RecoversTheBodysOwnSkeletonFromABvhTake) {
  const BodySkeleton s = MakeBodySkeleton(MakeOpenBody());
  double betas[kFitBetas] = {0.8, -0.5, 0.3, 0.0, 0.6};
  const BvhClip clip = BodyOwnTake(s, betas, 45);
  RetargetOptions options;
  options.unit_scale = 0.01;
  options.up_axis = "y";
  options.fit.log_summaries = false;
  const RetargetResult r = RetargetBvh(clip, "own.bvh", s, options);
  EXPECT_EQ(r.joint_map_name, "smpl");
  EXPECT_EQ(r.sequence.num_frames(), 45);
  EXPECT_DOUBLE_EQ(r.sequence.fps, 30.0);
  ASSERT_EQ(r.target_joints.sizes(), (std::vector<int64_t>{45, 22, 3}));
  EXPECT_LT(r.max_residual, 1e-3);
  // world z up, metres: the pelvis (BVH y = 95 cm) is 0.95 m up
  EXPECT_NEAR(r.target_joints[0][0][2].item<double>(), 0.95, 1e-9);

  const std::string path = testing::TempDir() + "/own.npz";
  WriteRetargetResult(path, r);
  const Npz npz = ReadNpz(path);
  EXPECT_EQ(npz.Tensor("poses").sizes(), (std::vector<int64_t>{45, 72}));
  EXPECT_EQ(npz.Tensor("fit_joints").sizes(), (std::vector<int64_t>{45, 22, 3}));
  EXPECT_EQ(npz.Tensor("joint_residuals").sizes(), (std::vector<int64_t>{45, 22}));
  const MotionSequence back = ReadAmass(path);
  EXPECT_EQ(back.gender, "neutral");
  EXPECT_EQ(back.betas.size(0), s.model_num_betas);
  EXPECT_NEAR(back.trans[7][1].item<double>(), r.sequence.trans[7][1].item<double>(), 1e-12);

  // Resampled to 15 Hz: every other frame, joints still on target.
  const RetargetResult half = ResampleRetargetResult(r, s, 15.0);
  EXPECT_EQ(half.sequence.num_frames(), 23);
  EXPECT_LT(half.max_residual, 1e-3);
  EXPECT_NEAR(half.target_joints[3][5][0].item<double>(), r.target_joints[6][5][0].item<double>(), 1e-12);
}

TEST(BvhRetargeter, UnknownRigFailsWithTheUnmappedNames) {
  BvhClip clip;
  clip.frame_time = 0.1;
  for (const char* name : {"Pelvis", "Thigh.L", "Shin.L"}) {
    BvhJoint j;
    j.name = name;
    j.parent = clip.joints.empty() ? -1 : static_cast<int>(clip.joints.size()) - 1;
    j.channels = {BvhChannel::kZrotation};
    clip.joints.push_back(j);
  }
  clip.frames = Eigen::MatrixXd::Zero(2, 3);
  const BodySkeleton s = MakeBodySkeleton(MakeOpenBody());
  try {
    RetargetBvh(clip, "odd.bvh", s, {});
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "odd.bvh: no built-in joint map fits this rig (pass --joint_map MAP.json); "
              "unmapped BVH joints: Pelvis, Thigh.L, Shin.L");
  }
  EXPECT_THROW(UpAxisToWorld("w"), Error);
  EXPECT_TRUE(UpAxisToWorld("y").isApprox((Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished()));
}

TEST(BvhRetargeter, SharedBandaiAndCmuTakesFitWithinTwoCentimetres) {
  MDVAE_REQUIRE_SHARED_DATA(shared);
  const BodySkeleton s = MakeBodySkeleton(MakeOpenBody());
  RetargetOptions options;
  options.max_frames = 60;
  options.fit.log_summaries = false;
  const std::string bandai = shared + "/bandai/dataset/Bandai-Namco-Research-Motiondataset-1/data/"
                                      "dataset-1_walk_normal_001.bvh";
  const std::string cmu = shared + "/cmu/131_02.bvh";
  const std::vector<std::tuple<std::string, std::string, double>> takes = {
      {bandai, "bandai", 0.01}, {cmu, "cmu", kCmuUnitInMetres}};
  for (const auto& [path, map, scale] : takes) {
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing";
    const RetargetResult r = RetargetBvhFile(path, s, options);
    EXPECT_EQ(r.joint_map_name, map);
    EXPECT_EQ(r.up_axis, "y");
    EXPECT_NEAR(r.unit_scale, scale, 1e-9);
    EXPECT_EQ(r.sequence.num_frames(), 60);
    EXPECT_LE(r.mean_residual, 0.02) << path;
  }
}

}  // namespace
}  // namespace mdvae
