#include "fitting/sequence_to_bvh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <fstream>
#include <random>

#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_writer.h"
#include "common/error.h"
#include "fitting/bvh_retargeter.h"
#include "common/atomic_file.h"
#include "fitting/joint_map.h"
#include "bodyfit/fit_targets.h"
#include "kernels/joint_names.h"
#include "smpl/open_body.h"
#include "test_support.h"
#include "fitting/body_skeleton.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// A standing body (root turned model y up -> world z up) walking along x with
// smooth, non-trivial joint rotations (limbs up to 0.3 rad per axis, spine
// 0.1) and a non-zero shape.
MotionSequence TestSequence(int frames, double fps, bool zero_betas = false) {
  MotionSequence seq;
  seq.fps = fps;
  seq.gender = "neutral";
  seq.root_orient = torch::zeros({frames, 3}, kF64);
  seq.pose_body = torch::zeros({frames, 63}, kF64);
  seq.trans = torch::zeros({frames, 3}, kF64);
  seq.betas = torch::zeros({16}, kF64);
  if (!zero_betas) {
    const double b[6] = {1.2, -0.8, 0.5, 0.9, -0.6, 0.4};
    for (int i = 0; i < 6; ++i) seq.betas[i] = b[i];
  }
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    const Eigen::Matrix3d r = Eigen::Matrix3d(Eigen::AngleAxisd(0.4 * std::sin(t), Eigen::Vector3d::UnitZ())) *
                              Eigen::AngleAxisd(M_PI / 2 + 0.2 * std::sin(2 * t), Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(0.15 * std::cos(3 * t), Eigen::Vector3d::UnitZ());
    const Eigen::AngleAxisd aa(r);
    for (int k = 0; k < 3; ++k) seq.root_orient[f][k] = aa.angle() * aa.axis()[k];
    for (int c = 0; c < 63; ++c) {
      // Spine, neck and head (joints 3, 6, 9, 12, 15) bend less than the limbs.
      const int joint = 1 + c / 3;
      const bool spine = joint == 3 || joint == 6 || joint == 9 || joint == 12 || joint == 15;
      seq.pose_body[f][c] = (spine ? 0.1 : 0.3) * std::sin((0.9 + 0.11 * c) * t + 0.7 * c);
    }
    seq.trans[f][0] = 0.8 * t;
    seq.trans[f][1] = 0.1 * std::sin(t);
    seq.trans[f][2] = 0.9 + 0.03 * std::sin(5 * t);
  }
  return seq;
}

std::array<double, kFitBetas> Betas(const MotionSequence& seq) {
  std::array<double, kFitBetas> b{};
  for (int i = 0; i < kFitBetas && i < seq.betas.size(0); ++i) b[i] = seq.betas[i].item<double>();
  return b;
}

// The body's world joints [3 x 22] at frame f.
Eigen::Matrix3Xd BodyJoints(const BodySkeleton& s, const MotionSequence& seq, int f) {
  FrameParams p{};
  for (int k = 0; k < 3; ++k) p[k] = seq.root_orient[f][k].item<double>();
  for (int k = 0; k < 63; ++k) p[3 + k] = seq.pose_body[f][k].item<double>();
  for (int k = 0; k < 3; ++k) p[kPoseParams + k] = seq.trans[f][k].item<double>();
  const auto betas = Betas(seq);
  const auto j = FrameJoints(s, betas.data(), p);
  return Eigen::Map<const Eigen::Matrix3Xd>(j.data(), 3, kFitJoints);
}

// World positions (z up, metres) of a Y-up BVH in `metres_per_unit`.
std::vector<Eigen::Matrix3Xd> WorldFk(const BvhClip& clip, double metres_per_unit) {
  std::vector<Eigen::Matrix3Xd> fk = BvhForwardKinematics(clip);
  for (auto& x : fk) x = metres_per_unit * UpAxisToWorld("y") * x;
  return fk;
}

const BodySkeleton& OpenSkeleton() {
  static const BodySkeleton s = MakeBodySkeleton(MakeOpenBody());
  return s;
}

TEST(RotationToBvhAngles, ReproducesRotationsInEveryChannelOrder) {
  using C = BvhChannel;
  const std::vector<std::vector<C>> orders = {
      {C::kZrotation, C::kYrotation, C::kXrotation}, {C::kZrotation, C::kXrotation, C::kYrotation},
      {C::kXrotation, C::kYrotation, C::kZrotation}, {C::kXrotation, C::kZrotation, C::kYrotation},
      {C::kYrotation, C::kXrotation, C::kZrotation}, {C::kYrotation, C::kZrotation, C::kXrotation},
      {C::kZrotation, C::kXrotation, C::kZrotation}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& order : orders) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::Matrix3d r =
          Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
      const std::vector<double> a = RotationToBvhAngles(r, order, nullptr);
      ASSERT_EQ(a.size(), 3u);
      EXPECT_LT((BvhChannelRotation(order, a.data()) - r).norm(), 1e-9);
    }
  }
  // Two channels: a rotation they can hold comes back exactly.
  const std::vector<C> zx = {C::kZrotation, C::kXrotation};
  const double zx_angles[2] = {30.0, -50.0};
  const std::vector<double> a = RotationToBvhAngles(BvhChannelRotation(zx, zx_angles), zx, nullptr);
  EXPECT_NEAR(a[0], 30.0, 1e-7);
  EXPECT_NEAR(a[1], -50.0, 1e-7);
}

TEST(RotationToBvhAngles, StaysNearThePreviousFrame) {
  const std::vector<BvhChannel> zyx = {BvhChannel::kZrotation, BvhChannel::kYrotation,
                                       BvhChannel::kXrotation};
  // 350 degrees about z, then 370: no jump back to -10 or 10.
  const double previous[3] = {350.0, 0.0, 0.0};
  const double turned[3] = {370.0, 0.0, 0.0};
  const std::vector<double> a =
      RotationToBvhAngles(BvhChannelRotation(zyx, turned), zyx, previous);
  EXPECT_NEAR(a[0], 370.0, 1e-9);
  EXPECT_NEAR(a[1], 0.0, 1e-9);
  EXPECT_NEAR(a[2], 0.0, 1e-9);
  // The other branch of the middle angle (Y = 180 - 10) when it is nearer.
  const double flipped_prev[3] = {175.0, 172.0, 178.0};
  const double flipped[3] = {180.0, 170.0, 180.0};
  const std::vector<double> b = RotationToBvhAngles(BvhChannelRotation(zyx, flipped), zyx, flipped_prev);
  EXPECT_NEAR(b[0], 180.0, 1e-7);
  EXPECT_NEAR(b[1], 170.0, 1e-7);
  EXPECT_NEAR(b[2], 180.0, 1e-7);
}

TEST(SequenceToBodyBvh, IsTheBodysSkeletonInCentimetresYUp) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(12, 30.0);
  const BvhClip clip = SequenceToBodyBvh(seq, s);
  EXPECT_DOUBLE_EQ(clip.frame_time, 1.0 / 30.0);
  EXPECT_EQ(clip.num_frames(), 12);
  EXPECT_EQ(clip.num_joints(), 22 + 5);  // + End Sites of head, wrists, feet
  EXPECT_EQ(clip.joints[0].name, "pelvis");
  EXPECT_EQ(clip.joints[0].channels.size(), 6u);
  const auto betas = Betas(seq);
  const std::vector<double> rest = SkeletonRestJoints(s, betas.data());
  for (int j = 1; j < kFitJoints; ++j) {
    const int c = clip.JointIndex(SmplJointNames()[j]);
    ASSERT_GE(c, 0) << j;
    EXPECT_EQ(clip.joints[c].channels.size(), 3u);
    EXPECT_EQ(clip.joints[clip.joints[c].parent].name, SmplJointNames()[s.parents[j]]);
    const int p = s.parents[j];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(clip.joints[c].offset[k], 100.0 * (rest[3 * j + k] - rest[3 * p + k]), 1e-12);
    }
  }
  // The BVH's joints are the body's joints.
  const std::vector<Eigen::Matrix3Xd> fk = WorldFk(clip, 0.01);
  double worst = 0.0;
  for (int f = 0; f < 12; ++f) {
    const Eigen::Matrix3Xd body = BodyJoints(s, seq, f);
    for (int j = 0; j < kFitJoints; ++j) {
      worst = std::max(worst, (fk[f].col(clip.JointIndex(SmplJointNames()[j])) - body.col(j)).norm());
    }
  }
  EXPECT_LT(worst, 1e-12);
  // Written and read back: the same numbers, and the built-in "smpl" map, cm and y up.
  const std::string path = testing::TempDir() + "/body.bvh";
  WriteBvh(path, clip);
  const BvhClip back = ReadBvh(path);
  EXPECT_EQ(back.frames, clip.frames);
  EXPECT_EQ(ResolveTakeJointMap(back, path, "").name, "smpl");
  const ResolvedJointMap map = ResolveTakeJointMap(back, path, "");
  const TakeAxes axes = ResolveTakeAxes(back, path, 0.0, "", &map);
  EXPECT_EQ(axes.up_axis, "y");
  EXPECT_DOUBLE_EQ(axes.unit_scale, 0.01);
}

TEST(SequenceToBodyBvh, ExportThenImportReproducesTheJointsWithinAMillimetre) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(60, 30.0);
  const std::string path = testing::TempDir() + "/roundtrip.bvh";
  WriteBvh(path, SequenceToBodyBvh(seq, s));
  RetargetOptions options;  // what import-bvh runs: guessed unit and axis, real-take budget
  options.fit = RealTakeFitOptions();
  options.fit.log_summaries = false;
  const RetargetResult r = RetargetBvhFile(path, s, options);
  EXPECT_EQ(r.joint_map_name, "smpl");
  ASSERT_EQ(r.sequence.num_frames(), 60);
  EXPECT_DOUBLE_EQ(r.sequence.fps, 30.0);
  double worst = 0.0, sum = 0.0;
  for (int f = 0; f < 60; ++f) {
    const Eigen::Matrix3Xd body = BodyJoints(s, seq, f);
    for (int j = 0; j < kFitJoints; ++j) {
      Eigen::Vector3d fit;
      for (int k = 0; k < 3; ++k) fit[k] = r.fit_joints[f][j][k].item<double>();
      const double d = (fit - body.col(j)).norm();
      worst = std::max(worst, d);
      sum += d;
    }
  }
  std::printf("export -> import round trip: mean %.4f mm, max %.4f mm over 60 frames x 22 joints\n",
              1000.0 * sum / (60 * 22), 1000.0 * worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(SequenceToRigBvh, OnTheBodysOwnSkeletonItIsTheBodyExport) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(10, 30.0);
  const BvhClip body = SequenceToBodyBvh(seq, s);
  const BvhClip rig = SequenceToRigBvh(seq, s, body, "rig.bvh");
  ASSERT_EQ(rig.num_frames(), 10);
  const auto a = WorldFk(body, 0.01), b = WorldFk(rig, 0.01);
  for (int f = 0; f < 10; ++f) EXPECT_LT((a[f] - b[f]).cwiseAbs().maxCoeff(), 1e-9) << f;
}

// The body BVH with the arms lowered by 45 degrees in the rest pose (an A-pose
// rig): the same bones, another rest pose.
BvhClip APoseRig(const BvhClip& t_pose) {
  BvhClip rig = t_pose;
  for (const char* side : {"left", "right"}) {
    const double sign = std::string(side) == "left" ? -1.0 : 1.0;
    const Eigen::Matrix3d down = Eigen::AngleAxisd(sign * M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const std::string joint : {"_elbow", "_wrist", "_wrist_End"}) {
      auto& o = rig.joints[rig.JointIndex(side + joint)].offset;
      o = down * o;
    }
  }
  return rig;
}

TEST(SequenceToRigBvh, AnAPoseRigFollowsATPoseBody) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(10, 30.0);
  const BvhClip body = SequenceToBodyBvh(seq, s);
  const BvhClip a_pose = APoseRig(body);
  // In the rest pose the arm really points down-and-out.
  const Eigen::Vector3d elbow_rest = a_pose.joints[a_pose.JointIndex("left_elbow")].offset;
  EXPECT_NEAR(elbow_rest.normalized().y(), -std::sqrt(0.5), 0.1);
  const BvhClip driven = SequenceToRigBvh(seq, s, a_pose, "a_pose.bvh");
  const auto want = WorldFk(body, 0.01), got = WorldFk(driven, 0.01);
  for (int f = 0; f < 10; ++f) {
    for (int j = 0; j < body.num_joints(); ++j) {
      if (body.joints[j].end_site) continue;  // End Sites are not mapped
      EXPECT_LT((want[f].col(j) - got[f].col(j)).norm(), 1e-9) << f << " " << body.joints[j].name;
    }
  }
}

TEST(SequenceToRigBvh, OtherBoneLengthsAndRateKeepTheBoneDirections) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(31, 30.0);
  BvhClip rig = SequenceToBodyBvh(TestSequence(2, 60.0, /*zero_betas=*/true), s);
  const BvhClip out = SequenceToRigBvh(seq, s, rig, "rig.bvh");
  EXPECT_DOUBLE_EQ(out.frame_time, rig.frame_time);
  ASSERT_EQ(out.num_frames(), 61);  // 1 s at 60 Hz
  // Rig offsets are the rig's own (zero-beta) ones.
  EXPECT_EQ(out.joints[3].offset, rig.joints[3].offset);
  const auto fk = WorldFk(out, 0.01);
  // Output frame 2k is input frame k: bone directions of single-child bones match.
  for (int f = 0; f < 31; f += 5) {
    const Eigen::Matrix3Xd body = BodyJoints(s, seq, f);
    for (const auto& [from, to] : std::vector<std::pair<int, int>>{
             {smpl_joint::kLHip, smpl_joint::kLKnee}, {smpl_joint::kRKnee, smpl_joint::kRAnkle},
             {smpl_joint::kLShoulder, smpl_joint::kLElbow}, {smpl_joint::kRElbow, smpl_joint::kRWrist},
             {smpl_joint::kNeck, smpl_joint::kHead}}) {
      const Eigen::Vector3d want = (body.col(to) - body.col(from)).normalized();
      const int a = out.JointIndex(SmplJointNames()[from]), b = out.JointIndex(SmplJointNames()[to]);
      const Eigen::Vector3d got = (fk[2 * f].col(b) - fk[2 * f].col(a)).normalized();
      EXPECT_LT((want - got).norm(), 1e-9) << f << " " << from << "->" << to;
    }
    // The rig is placed where its joints best fit the body's (least squares over
    // the mapped joints, all 22 here): their residuals average to zero, although
    // its shorter bones leave its root off the pelvis.
    Eigen::Vector3d mean_residual = Eigen::Vector3d::Zero();
    for (int j = 0; j < 22; ++j) {
      mean_residual += fk[2 * f].col(out.JointIndex(SmplJointNames()[j])) - body.col(j);
    }
    EXPECT_LT(mean_residual.norm() / 22.0, 1e-9) << f;
    EXPECT_GT((fk[2 * f].col(0) - body.col(0)).norm(), 1e-3) << f;
  }
}

TEST(SequenceToRigBvh, DrivesTheBandaiRigAndImportsBack) {
  const std::string path = testing::SourceDir() + "/data/mocap/dataset-1_walk_normal_001.bvh";
  const BvhClip rig = ReadBvh(path);
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(30, 30.0);
  const BvhClip out = SequenceToRigBvh(seq, s, rig, path);
  ASSERT_EQ(out.num_frames(), 30);
  const std::vector<int> starts = out.ChannelStarts();
  const int root = out.JointIndex("joint_Root"), hips = out.JointIndex("Hips");
  for (int f = 0; f < 30; ++f) {
    // Unmapped joint_Root keeps its rest rotation; Hips' position channels its OFFSET.
    for (int c = 3; c < 6; ++c) EXPECT_EQ(out.frames(f, starts[root] + c), 0.0);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out.frames(f, starts[hips] + c), rig.joints[hips].offset[c]);
  }
  // Mapped single-child bones point where the body's do (Bandai: cm, y up).
  const auto fk = WorldFk(out, 0.01);
  for (int f = 0; f < 30; f += 7) {
    const Eigen::Matrix3Xd body = BodyJoints(s, seq, f);
    const Eigen::Vector3d want = (body.col(smpl_joint::kLWrist) - body.col(smpl_joint::kLElbow)).normalized();
    const Eigen::Vector3d got =
        (fk[f].col(out.JointIndex("Hand_L")) - fk[f].col(out.JointIndex("LowerArm_L"))).normalized();
    EXPECT_LT((want - got).norm(), 1e-9) << f;
  }
  // Imported back, the Bandai map fits it like a real Bandai take.
  RetargetOptions options;
  options.fit = RealTakeFitOptions();
  options.fit.log_summaries = false;
  const RetargetResult r = RetargetBvh(out, "exported.bvh", s, options);
  EXPECT_EQ(r.joint_map_name, "bandai");
  EXPECT_LT(r.mean_residual, 0.02);
}

// A rig whose root is not mapped but carries the hips and the spine (as the Daz-friendly CMU
// rig's `hip` does): the body's own skeleton with a map that leaves the pelvis out. Turned
// round, the body must not get its hips swapped: the root turns with the body's pelvis.
TEST(SequenceToRigBvh, AnUnmappedRootAboveTheHipsTurnsWithThePelvis) {
  const BodySkeleton& s = OpenSkeleton();
  MotionSequence seq = TestSequence(12, 30.0);
  for (int f = 0; f < 12; ++f) {
    Eigen::Vector3d aa(seq.root_orient[f][0].item<double>(), seq.root_orient[f][1].item<double>(),
                       seq.root_orient[f][2].item<double>());
    const Eigen::Matrix3d r = Eigen::AngleAxisd(M_PI * f / 11.0, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(aa.norm(), aa.normalized()).toRotationMatrix();
    const Eigen::AngleAxisd turned(r);
    for (int k = 0; k < 3; ++k) seq.root_orient[f][k] = turned.angle() * turned.axis()[k];
  }
  const BvhClip rig = SequenceToBodyBvh(seq, s);
  JointMap map;
  map.name = "no_pelvis";
  for (int j = 1; j < 22; ++j) map.entries.push_back({SmplJointNames()[j], SmplJointNames()[j], 1.0});
  const std::string map_path = testing::TempDir() + "/no_pelvis.json";
  WriteFileAtomically(map_path, JointMapToJson(map));
  RigExportOptions options;
  options.joint_map_path = map_path;
  const BvhClip out = SequenceToRigBvh(seq, s, rig, "rig.bvh", options);
  const auto fk = WorldFk(out, 0.01);
  for (int f = 0; f < 12; ++f) {
    const Eigen::Matrix3Xd body = BodyJoints(s, seq, f);
    for (int j : {smpl_joint::kLHip, smpl_joint::kRHip, smpl_joint::kLAnkle, smpl_joint::kRAnkle}) {
      // Within 0.3 mm (the rotation fit's weak prior toward the pelvis's own rotation); held at
      // rest, the root left the turned body's hips up to a hip width (~0.2 m) off.
      EXPECT_LT((fk[f].col(out.JointIndex(SmplJointNames()[j])) - body.col(j)).norm(), 1e-3) << f << " " << j;
    }
  }
}

// What a studio gets back: a take imported, written on its own rig and imported
// again. The rig's hips sit 4-5 cm from the fitted pelvis; placing the rig's root on
// the pelvis moved the re-imported body by that much (47 mm on these frames).
TEST(SequenceToRigBvh, ARealTakeExportedOnItsRigImportsBackToTheSameJoints) {
  const std::string path = testing::SourceDir() + "/data/mocap/dataset-1_walk_normal_001.bvh";
  BvhClip take = ReadBvh(path);
  take.frames = Eigen::MatrixXd(take.frames.topRows(40));
  const BodySkeleton& s = OpenSkeleton();
  RetargetOptions options;
  options.fit = RealTakeFitOptions();
  options.fit.log_summaries = false;
  const RetargetResult first = RetargetBvh(take, path, s, options);
  const BvhClip exported = SequenceToRigBvh(first.sequence, s, take, path);
  const RetargetResult again = RetargetBvh(exported, "exported.bvh", s, options);
  const double mpjpe_m = (again.fit_joints - first.fit_joints).norm(2, /*dim=*/-1).mean().item<double>();
  // 7.3 mm: the rig's own bone lengths and the fit's residuals (5-6 mm on Bandai takes) stay.
  EXPECT_LT(mpjpe_m, 0.010);
}

BvhClip TinyRig(const std::vector<std::string>& names) {
  BvhClip clip;
  clip.frame_time = 0.1;
  for (const auto& name : names) {
    BvhJoint j;
    j.name = name;
    j.parent = clip.joints.empty() ? -1 : clip.num_joints() - 1;
    j.offset = Eigen::Vector3d(0, clip.joints.empty() ? 0.0 : 10.0, 0);
    j.channels = {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
    clip.joints.push_back(j);
  }
  clip.frames = Eigen::MatrixXd::Zero(2, clip.num_channels());
  return clip;
}

TEST(SequenceToRigBvh, BadInputGivesOneLine) {
  const BodySkeleton& s = OpenSkeleton();
  const MotionSequence seq = TestSequence(4, 30.0);
  EXPECT_EQ(ErrorOf([&] { SequenceToRigBvh(seq, s, TinyRig({"Pelvis", "Thigh.L", "Shin.L"}), "odd.bvh"); }),
            "odd.bvh: no built-in joint map fits this rig (pass --joint_map MAP.json); "
            "unmapped BVH joints: Pelvis, Thigh.L, Shin.L");
  const std::string map_path = testing::TempDir() + "/map.json";
  std::ofstream(map_path) << "{\"joints\": {\"Pelvis\": \"pelvis\", \"Knee.L\": \"left_knee\"}}";
  RigExportOptions with_map;
  with_map.joint_map_path = map_path;
  EXPECT_EQ(ErrorOf([&] {
              SequenceToRigBvh(seq, s, TinyRig({"Pelvis", "Thigh.L", "Shin.L"}), "odd.bvh", with_map);
            }),
            map_path + ": BVH joint 'Knee.L' is not in odd.bvh");
  BvhClip no_frames = TinyRig({"Pelvis"});
  no_frames.frames.resize(0, 3);
  EXPECT_EQ(ErrorOf([&] { SequenceToRigBvh(seq, s, no_frames, "r.bvh"); }), "r.bvh: the take has no frames");
  MotionSequence zero_rate = seq;
  zero_rate.fps = 0.0;
  EXPECT_EQ(ErrorOf([&] { SequenceToBodyBvh(zero_rate, s); }),
            "sequence: frame rate must be positive, got 0");
  MotionSequence nan_pose = seq;
  nan_pose.pose_body = seq.pose_body.clone();
  nan_pose.pose_body[2][5] = std::nan("");
  EXPECT_NE(ErrorOf([&] { SequenceToBodyBvh(nan_pose, s); }).find("sequence: "), std::string::npos);
}

// Takes built in memory (denoise --bvh, tests) get the checks ReadBvh makes of files.
TEST(RetargetBvh, InMemoryTakesWithNoFramesNanOrRateZeroFail) {
  const BodySkeleton& s = OpenSkeleton();
  BvhClip clip = SequenceToBodyBvh(TestSequence(3, 30.0), s);
  BvhClip empty = clip;
  empty.frames.resize(0, clip.num_channels());
  EXPECT_EQ(ErrorOf([&] { RetargetBvh(empty, "t.bvh", s, {}); }), "t.bvh: the take has no frames");
  BvhClip nan = clip;
  nan.frames(1, 4) = std::nan("");
  EXPECT_EQ(ErrorOf([&] { RetargetBvh(nan, "t.bvh", s, {}); }),
            "t.bvh: non-finite value in frame 1, channel 'pelvis Yrotation'");
  BvhClip rate = clip;
  rate.frame_time = 0.0;
  EXPECT_EQ(ErrorOf([&] { RetargetBvh(rate, "t.bvh", s, {}); }),
            "t.bvh: frame time must be a positive, finite number of seconds, got 0");
}

}  // namespace
}  // namespace mdvae
