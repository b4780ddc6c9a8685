#include "fitting/bvh_retargeter.h"

#include <Eigen/Geometry>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bvh/bvh_discontinuities.h"
#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"
#include "bvh/bvh_skeleton_guess.h"
#include "common/error.h"
#include "fitting/internal/builtin_joint_maps.h"
#include "fitting/joint_map.h"
#include "fitting/internal/pose_fit.h"
#include "fitting/internal/shape_fit.h"
#include "io_torch/npy_tensor.h"
#include "motion/resample.h"
#include "smpl/body_model_data.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

const auto kF64 = torch::TensorOptions().dtype(torch::kFloat64);

// Joint positions and residuals of every frame from fitted parameters.
void FillJointsAndResiduals(const BodySkeleton& skeleton, RetargetResult* r) {
  const int64_t n = r->sequence.num_frames();
  const int64_t m = static_cast<int64_t>(r->target_body_joint.size());
  r->fit_joints = torch::zeros({n, kFitJoints, 3}, kF64);
  r->joint_residuals = torch::zeros({n, m}, kF64);
  const torch::Tensor ro = r->sequence.root_orient.to(torch::kFloat64).contiguous();
  const torch::Tensor pb = r->sequence.pose_body.to(torch::kFloat64).contiguous();
  const torch::Tensor tr = r->sequence.trans.to(torch::kFloat64).contiguous();
  const torch::Tensor tj = r->target_joints.contiguous();
  const double* ro_p = ro.data_ptr<double>();
  const double* pb_p = pb.data_ptr<double>();
  const double* tr_p = tr.data_ptr<double>();
  const double* tj_p = tj.data_ptr<double>();
  double* fj = r->fit_joints.data_ptr<double>();
  double* res = r->joint_residuals.data_ptr<double>();
  double sum = 0.0, worst = 0.0;
  for (int64_t f = 0; f < n; ++f) {
    FrameParams p{};
    std::copy(ro_p + 3 * f, ro_p + 3 * f + 3, p.begin());
    std::copy(pb_p + 63 * f, pb_p + 63 * f + 63, p.begin() + 3);
    std::copy(tr_p + 3 * f, tr_p + 3 * f + 3, p.begin() + kPoseParams);
    const auto joints = FrameJoints(skeleton, r->betas.data(), p);
    std::copy(joints.begin(), joints.end(), fj + f * kFitJoints * 3);
    for (int64_t k = 0; k < m; ++k) {
      const int j = r->target_body_joint[k];
      const double* t = tj_p + (f * m + k) * 3;
      const double d = std::sqrt((joints[3 * j] - t[0]) * (joints[3 * j] - t[0]) +
                                 (joints[3 * j + 1] - t[1]) * (joints[3 * j + 1] - t[1]) +
                                 (joints[3 * j + 2] - t[2]) * (joints[3 * j + 2] - t[2]));
      res[f * m + k] = d;
      sum += d;
      worst = std::max(worst, d);
    }
  }
  r->mean_residual = n * m > 0 ? sum / static_cast<double>(n * m) : 0.0;
  r->max_residual = worst;
}

}  // namespace

BodySkeleton LoadBodySkeleton(const std::string& body_path) {
  return MakeBodySkeleton(LoadBodyModelData(body_path));
}

Eigen::Matrix3d UpAxisToWorld(const std::string& up_axis) {
  std::string a = up_axis;
  double sign = 1.0;
  if (!a.empty() && (a[0] == '-' || a[0] == '+')) {
    sign = a[0] == '-' ? -1.0 : 1.0;
    a = a.substr(1);
  }
  Eigen::Vector3d up;
  if (a == "x" || a == "X") {
    up = Eigen::Vector3d::UnitX();
  } else if (a == "y" || a == "Y") {
    up = Eigen::Vector3d::UnitY();
  } else if (a == "z" || a == "Z") {
    up = Eigen::Vector3d::UnitZ();
  } else {
    throw MakeError("--up_axis", "'", up_axis, "' is not one of x, y, z (optionally -x, -y, -z)");
  }
  up *= sign;
  if (up.z() < -0.5) return Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  // Y up turns about x by +90 degrees: (x, y, z) -> (x, -z, y).
  return Eigen::Quaterniond::FromTwoVectors(up, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

ResolvedJointMap ResolveTakeJointMap(const BvhClip& clip, const std::string& where,
                                     const std::string& joint_map_path) {
  std::vector<std::string> all_names, joint_names;
  for (const auto& j : clip.joints) {
    all_names.push_back(j.name);
    if (!j.end_site) joint_names.push_back(j.name);
  }
  if (joint_map_path.empty()) {
    const JointMap& builtin = SelectBuiltinJointMap(joint_names, where);
    return ResolveJointMap(builtin, all_names, "joint map '" + builtin.name + "'", where, true);
  }
  return ResolveJointMap(ReadJointMap(joint_map_path), all_names, joint_map_path, where);
}

namespace {

// The up axis from the mapped spine: the mean direction from the pelvis to the
// neck or head over up to 64 frames, when the map has both. Unlike the
// skeleton's extents it is not fooled by a T-pose, whose arm span rivals its
// height.
bool GuessUpAxisFromSpine(const BvhClip& clip, const ResolvedJointMap& map, std::string* up) {
  int pelvis = -1, top = -1;
  for (int k = 0; k < map.size(); ++k) {
    if (map.body_joint[k] == smpl_joint::kPelvis) pelvis = map.bvh_joint[k];
    if (map.body_joint[k] == smpl_joint::kHead) top = map.bvh_joint[k];
    if (map.body_joint[k] == smpl_joint::kNeck && top < 0) top = map.bvh_joint[k];
  }
  if (pelvis < 0 || top < 0) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const int n = clip.num_frames(), samples = std::min(n, 64);
  for (int i = 0; i < samples; ++i) {
    const BvhPose pose = BvhPoseAtFrame(clip, static_cast<int>(static_cast<int64_t>(i) * n / samples));
    const Eigen::Vector3d d = pose.positions.col(top) - pose.positions.col(pelvis);
    if (d.norm() > 0.0) sum += d.normalized();
  }
  int axis = 0;
  sum.cwiseAbs().maxCoeff(&axis);
  // Only a clear answer: the spine within ~45 degrees of one axis on average.
  if (std::abs(sum[axis]) < 0.7 * samples) return false;
  *up = std::string(sum[axis] < 0 ? "-" : "") + "xyz"[axis];
  return true;
}

}  // namespace

TakeAxes ResolveTakeAxes(const BvhClip& clip, const std::string& where, double unit_scale,
                         const std::string& up_axis, const ResolvedJointMap* map) {
  TakeAxes a;
  if (up_axis.empty()) {
    if (map == nullptr || !GuessUpAxisFromSpine(clip, *map, &a.up_axis)) {
      const BvhUpAxisGuess g = GuessBvhUpAxis(clip);
      a.up_axis = std::string(g.sign < 0 ? "-" : "") + "xyz"[g.axis];
    }
  } else {
    a.up_axis = up_axis;
  }
  a.to_world = UpAxisToWorld(a.up_axis);
  if (unit_scale > 0.0 && std::isfinite(unit_scale)) {
    a.unit_scale = unit_scale;
  } else if (unit_scale != 0.0) {
    throw MakeError("--unit_scale", unit_scale, " is not a positive number");
  } else {
    const BvhUnitGuess g = GuessBvhUnit(clip);
    if (g.unit == BvhUnit::kUnknown) {
      LOG(WARNING) << where << ": unit not recognised (height " << g.height
                   << "), scaling to 1.7 m; pass --unit_scale to override";
    }
    a.unit_scale = g.metres_per_unit;
  }
  return a;
}

void ValidateTake(const BvhClip& clip, const std::string& where) {
  if (clip.num_frames() == 0) throw Error(where, "the take has no frames");
  if (!(clip.frame_time > 0.0) || !std::isfinite(clip.frame_time)) {
    throw MakeError(where, "frame time must be a positive, finite number of seconds, got ",
                    clip.frame_time);
  }
  if (clip.frames.cols() != clip.num_channels()) {
    throw MakeError(where, "frames have ", clip.frames.cols(), " columns but the joints have ",
                    clip.num_channels(), " channels");
  }
  for (int c = 0; c < clip.frames.cols(); ++c) {
    for (int f = 0; f < clip.num_frames(); ++f) {
      if (!std::isfinite(clip.frames(f, c))) {
        throw MakeError(where, "non-finite value in frame ", f, ", channel '",
                        clip.ChannelLabel(c), "'");
      }
    }
  }
}

RetargetResult RetargetBvh(const BvhClip& clip_in, const std::string& where,
                           const BodySkeleton& skeleton, const RetargetOptions& options) {
  ValidateTake(clip_in, where);
  const BvhClip* clip = &clip_in;
  BvhClip truncated;
  if (options.max_frames > 0 && options.max_frames < clip_in.num_frames()) {
    truncated = clip_in;
    truncated.frames = clip_in.frames.topRows(options.max_frames).eval();
    clip = &truncated;
  }
  const ResolvedJointMap map = ResolveTakeJointMap(*clip, where, options.joint_map_path);

  RetargetResult r;
  r.joint_map_name = map.name.empty() ? options.joint_map_path : map.name;
  const TakeAxes axes = ResolveTakeAxes(*clip, where, options.unit_scale, options.up_axis, &map);
  r.up_axis = axes.up_axis;
  r.unit_scale = axes.unit_scale;
  const Eigen::Matrix3d to_world = axes.to_world;
  BvhClip continuous;
  if (options.trim_jumps) {
    const BvhContinuousRange range = LongestContinuousRange(*clip, GuessBvhUnit(*clip).height, where);
    if (range.begin > 0 || range.end < clip->num_frames()) {
      LOG(WARNING) << where << ": " << range.jumps.size() << " jump(s) in the motion (first at frame "
                   << range.jumps.front() << "); keeping frames " << range.begin << ".." << range.end - 1
                   << " of " << clip->num_frames();
      r.source_first_frame = range.begin;
      r.jump_frames_dropped = clip->num_frames() - (range.end - range.begin);
      continuous = SliceBvhFrames(*clip, range.begin, range.end);
      clip = &continuous;
    }
  }

  // Targets in the world: z up, metres.
  const std::vector<Eigen::Matrix3Xd> positions = BvhForwardKinematics(*clip);
  const int n = static_cast<int>(positions.size());
  const int m = map.size();
  FitTargets targets;
  targets.body_joint = map.body_joint;
  targets.weight = map.weight;
  targets.frames.resize(n);
  const Eigen::Matrix3d scaled = r.unit_scale * to_world;
  for (int f = 0; f < n; ++f) {
    Eigen::Matrix3Xd t(3, m);
    for (int k = 0; k < m; ++k) t.col(k) = scaled * positions[f].col(map.bvh_joint[k]);
    targets.frames[f] = std::move(t);
  }

  const auto t0 = std::chrono::steady_clock::now();
  const ShapeFitResult shape = FitShape(skeleton, targets, options.fit);
  const auto t1 = std::chrono::steady_clock::now();
  const PoseFitResult poses = FitPoses(skeleton, shape.betas.data(), targets, shape, options.fit);
  r.shape_seconds = std::chrono::duration<double>(t1 - t0).count();
  r.pose_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  r.shape_report = shape.report;
  r.pose_report = poses.report;

  r.betas = shape.betas;
  r.target_names = map.bvh_names;
  r.target_body_joint = map.body_joint;
  MotionSequence& seq = r.sequence;
  seq.root_orient = torch::zeros({n, 3}, kF64);
  seq.pose_body = torch::zeros({n, 63}, kF64);
  seq.pose_hand = torch::zeros({n, 6}, kF64);  // SMPL joints 22, 23: poses N x 72
  seq.trans = torch::zeros({n, 3}, kF64);
  seq.betas = torch::zeros({std::max<int64_t>(skeleton.model_num_betas, 0)}, kF64);
  for (int64_t b = 0; b < std::min<int64_t>(kFitBetas, skeleton.model_num_betas); ++b) {
    seq.betas[b] = shape.betas[b];
  }
  seq.fps = clip->nominal_fps();
  seq.gender = "neutral";
  double* ro = seq.root_orient.data_ptr<double>();
  double* pb = seq.pose_body.data_ptr<double>();
  double* tr = seq.trans.data_ptr<double>();
  for (int f = 0; f < n; ++f) {
    const FrameParams& p = poses.params[f];
    std::copy(p.begin(), p.begin() + 3, ro + 3 * f);
    std::copy(p.begin() + 3, p.begin() + kPoseParams, pb + 63 * f);
    std::copy(p.begin() + kPoseParams, p.end(), tr + 3 * f);
  }
  r.target_joints = torch::zeros({n, m, 3}, kF64);
  double* tj = r.target_joints.data_ptr<double>();
  for (int f = 0; f < n; ++f) std::copy(targets.frames[f].data(), targets.frames[f].data() + 3 * m, tj + f * m * 3);
  FillJointsAndResiduals(skeleton, &r);
  return r;
}

RetargetResult RetargetBvhFile(const std::string& path, const BodySkeleton& skeleton,
                               const RetargetOptions& options) {
  return RetargetBvh(ReadBvh(path), path, skeleton, options);
}

RetargetResult ResampleRetargetResult(const RetargetResult& in, const BodySkeleton& skeleton,
                                      double fps) {
  RetargetResult r = in;
  if (std::abs(in.sequence.fps - fps) < 1e-9) return r;
  r.sequence = ResampleSequence(in.sequence, fps);
  const int64_t n = r.sequence.num_frames();
  const int64_t n_in = in.sequence.num_frames();
  // Same times as ResampleSequence: output k at input coordinate k * fps_in / fps.
  r.target_joints = torch::zeros({n, in.target_joints.size(1), 3}, kF64);
  for (int64_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) * in.sequence.fps / fps;
    int64_t i0 = static_cast<int64_t>(std::floor(s + 1e-9));
    i0 = std::min(i0, n_in - 1);
    const int64_t i1 = std::min(i0 + 1, n_in - 1);
    const double a = std::max(0.0, s - static_cast<double>(i0));
    r.target_joints[k] = (1.0 - a) * in.target_joints[i0] + a * in.target_joints[i1];
  }
  FillJointsAndResiduals(skeleton, &r);
  return r;
}

void WriteRetargetResult(const std::string& path, const RetargetResult& r) {
  Npz extra;
  extra.Set("fit_joints", r.fit_joints.to(torch::kFloat32).contiguous());
  extra.Set("target_joints", r.target_joints.to(torch::kFloat32).contiguous());
  extra.Set("joint_residuals", r.joint_residuals.to(torch::kFloat32).contiguous());
  std::string names;
  for (const auto& n : r.target_names) names += (names.empty() ? "" : ",") + n;
  extra.Set("target_names", NpyArray::FromString(names));
  WriteAmass(path, r.sequence, &extra);
}

}  // namespace mdvae
