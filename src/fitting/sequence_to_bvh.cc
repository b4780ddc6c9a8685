#include "fitting/sequence_to_bvh.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <glog/logging.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "bvh/bvh_forward_kinematics.h"
#include "common/error.h"
#include "fitting/internal/builtin_joint_maps.h"
#include "fitting/bvh_retargeter.h"
#include "fitting/joint_map.h"
#include "geometry/axis_rotation.h"
#include "motion/resample.h"
#include "smpl/joint_names.h"

namespace mdvae {
namespace {

constexpr double kDegrees = 180.0 / M_PI;
constexpr double kBodyBvhUnitsPerMetre = 100.0;  // the body BVH is in centimetres
// End Sites of the body BVH (head, wrists, feet) continue the last bone by this
// fraction of its length: for display only, no body joint sits there.
constexpr double kEndSiteFraction = 0.4;

// Body BVH coordinates (Y up) from the world (z up): the inverse of what the
// importer applies to a Y-up take.
Eigen::Matrix3d WorldToYUp() { return UpAxisToWorld("y").transpose(); }

std::array<double, kFitBetas> SequenceFitBetas(const MotionSequence& seq) {
  std::array<double, kFitBetas> betas{};
  if (!seq.betas.defined() || seq.betas.numel() == 0) return betas;
  const torch::Tensor b = seq.betas.to(torch::kFloat64).contiguous();
  const double* p = b.data_ptr<double>();
  bool dropped = false;
  for (int64_t i = 0; i < b.numel(); ++i) {
    if (!std::isfinite(p[i])) throw MakeError("sequence", "betas[", i, "] is not finite");
    if (i < kFitBetas) {
      betas[i] = p[i];
    } else {
      dropped = dropped || p[i] != 0.0;
    }
  }
  LOG_IF(WARNING, dropped) << "sequence: betas beyond the first " << kFitBetas << " are ignored";
  return betas;
}

// The body's joints at one frame: world positions and world rotations (the
// same forward kinematics as body_skeleton_fk.h, in Eigen).
struct BodyFrame {
  std::array<Eigen::Matrix3d, kFitJoints> local;
  std::array<Eigen::Matrix3d, kFitJoints> global;
  std::array<Eigen::Vector3d, kFitJoints> position;
};

Eigen::Matrix3d AxisAngleMatrix(const double* v) {
  const Eigen::Vector3d a(v[0], v[1], v[2]);
  const double angle = a.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, a / angle).toRotationMatrix();
}

// Flat float64 copies of a sequence's root_orient, pose_body and trans.
struct SequenceArrays {
  torch::Tensor root_orient, pose_body, trans;
  explicit SequenceArrays(const MotionSequence& seq)
      : root_orient(seq.root_orient.to(torch::kFloat64).contiguous()),
        pose_body(seq.pose_body.to(torch::kFloat64).contiguous()),
        trans(seq.trans.to(torch::kFloat64).contiguous()) {}
};

BodyFrame PoseBody(const BodySkeleton& s, const std::vector<double>& rest,
                   const SequenceArrays& a, int64_t f) {
  BodyFrame b;
  const double* ro = a.root_orient.data_ptr<double>() + 3 * f;
  const double* pb = a.pose_body.data_ptr<double>() + 63 * f;
  const double* tr = a.trans.data_ptr<double>() + 3 * f;
  for (int j = 0; j < kFitJoints; ++j) {
    b.local[j] = AxisAngleMatrix(j == 0 ? ro : pb + 3 * (j - 1));
    const Eigen::Vector3d rj(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
    const int p = s.parents[j];
    if (p < 0) {
      b.global[j] = b.local[j];
      b.position[j] = rj + Eigen::Vector3d(tr[0], tr[1], tr[2]);
    } else {
      const Eigen::Vector3d rp(rest[3 * p], rest[3 * p + 1], rest[3 * p + 2]);
      b.global[j] = b.global[p] * b.local[j];
      b.position[j] = b.position[p] + b.global[p] * (rj - rp);
    }
  }
  return b;
}

// Joints 0..21 in depth-first pre-order (children by index), as BVH lists them.
std::vector<int> PreOrder(const std::vector<int>& parents) {
  std::vector<int> order, stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (int c = kFitJoints - 1; c > j; --c) {
      if (parents[c] == j) stack.push_back(c);
    }
  }
  return order;
}

double Unwrap(double angle, double near) {
  return angle + 2.0 * M_PI * std::round((near - angle) / (2.0 * M_PI));
}

Eigen::Matrix3d EulerRotation(const std::vector<int>& axes, const std::vector<double>& radians) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (size_t i = 0; i < axes.size(); ++i) r = r * AxisRotation(axes[i], radians[i]);
  return r;
}

// Nearest (chordal) rotation R_a1(t1) ... R_ak(tk) to `target` by exact
// coordinate-wise maximisation of trace(target^T R): for one angle with the
// others fixed, trace(M R_a(t)) = c0 + c1 cos t + c2 sin t.
std::vector<double> CoordinateEuler(const Eigen::Matrix3d& target, const std::vector<int>& axes,
                                    std::vector<double> radians) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    for (size_t i = 0; i < axes.size(); ++i) {
      Eigen::Matrix3d before = Eigen::Matrix3d::Identity(), after = Eigen::Matrix3d::Identity();
      for (size_t k = 0; k < i; ++k) before = before * AxisRotation(axes[k], radians[k]);
      for (size_t k = i + 1; k < axes.size(); ++k) after = after * AxisRotation(axes[k], radians[k]);
      const Eigen::Matrix3d m = after * target.transpose() * before;
      const Eigen::Vector3d a = Eigen::Vector3d::Unit(axes[i]);
      Eigen::Matrix3d cross;
      cross << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
      const double c1 = m.trace() - a.dot(m * a);
      const double c2 = (m * cross).trace();
      if (std::abs(c1) + std::abs(c2) > 1e-300) radians[i] = std::atan2(c2, c1);
    }
  }
  return radians;
}


// The rotation taking unit vector a onto unit vector b by the shortest arc.
Eigen::Matrix3d Swing(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// One rig joint's view of its subtree: the nearest mapped joints below it,
// each with its rest vector from the joint (OFFSETs summed through unmapped
// joints, which keep their rest rotation).
struct DrivingTarget {
  int rig_joint;
  Eigen::Vector3d rest_vector;
};

std::vector<std::vector<DrivingTarget>> DrivingTargets(const BvhClip& rig,
                                                       const std::vector<int>& body_of) {
  const int n = rig.num_joints();
  std::vector<std::vector<int>> children(n);
  for (int j = 1; j < n; ++j) children[rig.joints[j].parent].push_back(j);
  std::vector<std::vector<DrivingTarget>> out(n);
  for (int j = 0; j < n; ++j) {
    std::vector<DrivingTarget> stack;
    for (int c : children[j]) stack.push_back({c, rig.joints[c].offset});
    while (!stack.empty()) {
      const DrivingTarget t = stack.back();
      stack.pop_back();
      if (body_of[t.rig_joint] >= 0) {
        out[j].push_back(t);
        continue;
      }
      for (int c : children[t.rig_joint]) stack.push_back({c, t.rest_vector + rig.joints[c].offset});
    }
  }
  return out;
}

// World rotation of a driven rig joint: `reference` (the body's rotation
// carried over) turned so that the rig's bones to its driving joints point
// along the body's bones between the same joints, `bones` (rig coordinates;
// directions, not positions: the rig keeps its own bone lengths). One bone:
// the shortest-arc swing, so the direction is exact and the twist is the
// body's. Several: the rotation that best aligns all bone directions (Wahba's
// problem by SVD), with the reference as a weak prior for nearly collinear bones.
Eigen::Matrix3d DrivenRotation(const Eigen::Matrix3d& reference,
                               const std::vector<DrivingTarget>& driving,
                               const std::vector<Eigen::Vector3d>& bones) {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> dirs;  // (rest, wanted) unit vectors
  for (size_t i = 0; i < driving.size(); ++i) {
    const Eigen::Vector3d& w = bones[i];
    if (driving[i].rest_vector.norm() < 1e-9 || w.norm() < 1e-9) continue;
    dirs.push_back({driving[i].rest_vector.normalized(), w.normalized()});
  }
  if (dirs.empty()) return reference;
  if (dirs.size() == 1) return Swing(reference * dirs[0].first, dirs[0].second) * reference;
  Eigen::Matrix3d b = 1e-3 * reference;
  for (const auto& [v, w] : dirs) b += w * v.transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace

std::vector<double> RotationToBvhAngles(const Eigen::Matrix3d& rotation,
                                        const std::vector<BvhChannel>& channels,
                                        const double* previous) {
  std::vector<int> axes;
  for (BvhChannel c : channels) {
    if (!IsPositionChannel(c)) axes.push_back(BvhChannelAxis(c));
  }
  const size_t k = axes.size();
  std::vector<double> prev(k, 0.0);
  if (previous != nullptr) {
    for (size_t i = 0; i < k; ++i) prev[i] = previous[i] / kDegrees;
  }
  std::vector<double> best;
  if (k == 3 && axes[0] != axes[1] && axes[1] != axes[2]) {
    // Closed form, then the other branch of the middle angle; both unwrapped.
    const Eigen::Vector3d e = rotation.eulerAngles(axes[0], axes[1], axes[2]);
    const std::vector<std::vector<double>> candidates = {
        {e[0], e[1], e[2]}, {e[0] + M_PI, M_PI - e[1], e[2] + M_PI}, {e[0] + M_PI, -e[1], e[2] + M_PI}};
    double best_distance = 0.0;
    for (auto c : candidates) {
      if ((EulerRotation(axes, c) - rotation).norm() > 1e-6) continue;
      double d = 0.0;
      for (size_t i = 0; i < 3; ++i) {
        c[i] = Unwrap(c[i], prev[i]);
        d += (c[i] - prev[i]) * (c[i] - prev[i]);
      }
      if (best.empty() || d < best_distance) {
        best = c;
        best_distance = d;
      }
    }
  }
  if (best.empty() && k > 0) {
    // Fewer (or repeated) axes: the nearest representable rotation.
    best = CoordinateEuler(rotation, axes, prev);
    for (size_t i = 0; i < k; ++i) best[i] = Unwrap(best[i], prev[i]);
  }
  for (double& a : best) a *= kDegrees;
  return best;
}

BvhClip SequenceToBodyBvh(const MotionSequence& seq, const BodySkeleton& skeleton) {
  ValidateSequence(seq, "sequence");
  const std::array<double, kFitBetas> betas = SequenceFitBetas(seq);
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas.data());
  const auto rest_joint = [&](int j) {
    return Eigen::Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
  };
  const std::vector<int> order = PreOrder(skeleton.parents);
  const auto& names = SmplJointNames();
  const Eigen::Matrix3d to_bvh = WorldToYUp();

  BvhClip clip;
  clip.frame_time = 1.0 / seq.fps;
  std::vector<int> clip_index(kFitJoints, -1);  // body joint -> BvhClip joint
  for (int j : order) {
    BvhJoint joint;
    joint.name = names[j];
    const int p = skeleton.parents[j];
    joint.parent = p < 0 ? -1 : clip_index[p];
    // SMPL offsets live in the parent's (model, y-up) frame, as BVH OFFSETs do.
    if (p >= 0) joint.offset = kBodyBvhUnitsPerMetre * (rest_joint(j) - rest_joint(p));
    if (p < 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    for (auto c : {BvhChannel::kZrotation, BvhChannel::kYrotation, BvhChannel::kXrotation}) {
      joint.channels.push_back(c);
    }
    clip_index[j] = clip.num_joints();
    clip.joints.push_back(joint);
    const bool leaf = std::find(skeleton.parents.begin(), skeleton.parents.end(), j) ==
                      skeleton.parents.end();
    if (leaf && p >= 0) {
      BvhJoint end;
      end.name = names[j] + "_End";
      end.parent = clip_index[j];
      end.end_site = true;
      end.offset = kEndSiteFraction * joint.offset;
      clip.joints.push_back(end);
    }
  }

  const int64_t n = seq.num_frames();
  clip.frames = Eigen::MatrixXd::Zero(n, clip.num_channels());
  const std::vector<int> starts = clip.ChannelStarts();
  const SequenceArrays arrays(seq);
  for (int64_t f = 0; f < n; ++f) {
    const BodyFrame body = PoseBody(skeleton, rest, arrays, f);
    for (int j : order) {
      const int col = starts[clip_index[j]];
      const bool root = skeleton.parents[j] < 0;
      const int rot_col = root ? col + 3 : col;
      if (root) {
        const Eigen::Vector3d x = kBodyBvhUnitsPerMetre * to_bvh * body.position[0];
        for (int k = 0; k < 3; ++k) clip.frames(f, col + k) = x[k];
      }
      // The root's rotation also carries the world z-up -> BVH Y-up turn.
      const Eigen::Matrix3d local = root ? Eigen::Matrix3d(to_bvh * body.local[0]) : body.local[j];
      const std::vector<BvhChannel> rotations(clip.joints[clip_index[j]].channels.end() - 3,
                                              clip.joints[clip_index[j]].channels.end());
      Eigen::Vector3d previous;
      if (f > 0) previous = clip.frames.block<1, 3>(f - 1, rot_col).transpose();
      const std::vector<double> angles =
          RotationToBvhAngles(local, rotations, f > 0 ? previous.data() : nullptr);
      for (int k = 0; k < 3; ++k) clip.frames(f, rot_col + k) = angles[k];
    }
  }
  return clip;
}

// A studio rig's root joint (its hips, or a floor projection above them) is rarely where the
// body's pelvis is: the import's fit leaves the rig's hips several centimetres from the pelvis
// (Bandai: 44 mm). Placing the root on the pelvis would move the whole rig by that offset, and a
// re-import would then move the body by it too. Since the rotations do not depend on where the
// root is, the whole skeleton translates with it, and the translation that best fits the mapped
// joints to their body joints (least squares, with the map's weights, as the import fits them)
// is the weighted mean of their residuals.
template <typename Target>
void ShiftRootOntoMappedJoints(const BvhClip& rig, const std::vector<int>& starts,
                               const std::vector<int>& body_of, const std::vector<double>& weight_of,
                               const Target& target,
                               const std::vector<Eigen::Vector3d>& position, int64_t f,
                               Eigen::MatrixXd* frames) {
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  double total_weight = 0.0;
  for (int j = 0; j < rig.num_joints(); ++j) {
    if (body_of[j] < 0) continue;
    shift += weight_of[j] * (target(j) - position[j]);
    total_weight += weight_of[j];
  }
  if (total_weight <= 0.0) return;
  shift /= total_weight;
  for (int j = 0; j < rig.num_joints(); ++j) {
    if (rig.joints[j].parent >= 0) continue;
    for (size_t c = 0; c < rig.joints[j].channels.size(); ++c) {
      const BvhChannel ch = rig.joints[j].channels[c];
      if (IsPositionChannel(ch)) (*frames)(f, starts[j] + c) += shift[BvhChannelAxis(ch)];
    }
  }
}

BvhClip SequenceToRigBvh(const MotionSequence& seq_in, const BodySkeleton& skeleton,
                         const BvhClip& rig, const std::string& rig_where,
                         const RigExportOptions& options) {
  ValidateSequence(seq_in, "sequence");
  ValidateTake(rig, rig_where);
  const ResolvedJointMap map = ResolveTakeJointMap(rig, rig_where, options.joint_map_path);
  const TakeAxes axes = ResolveTakeAxes(rig, rig_where, options.unit_scale, options.up_axis, &map);
  const double rig_fps = rig.nominal_fps();
  const MotionSequence seq =
      std::abs(rig_fps - seq_in.fps) <= 1e-6 * rig_fps ? seq_in : ResampleSequence(seq_in, rig_fps);
  const std::array<double, kFitBetas> betas = SequenceFitBetas(seq);
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas.data());

  const int nj = rig.num_joints();
  std::vector<int> body_of(nj, -1);  // rig joint -> body joint (-1: unmapped)
  std::vector<double> weight_of(nj, 0.0);
  for (int k = 0; k < map.size(); ++k) {
    body_of[map.bvh_joint[k]] = map.body_joint[k];
    weight_of[map.bvh_joint[k]] = map.weight[k];
  }
  const std::vector<std::vector<DrivingTarget>> driving = DrivingTargets(rig, body_of);
  // World -> rig coordinates, and the body's standing rest (model y up turned
  // to world z up): a body joint's rotation relative to it is what a mapped
  // rig joint inherits before its bones are aimed.
  const Eigen::Matrix3d to_rig = axes.to_world.transpose() / axes.unit_scale;
  const Eigen::Matrix3d rig_from_world = axes.to_world.transpose();
  const Eigen::Matrix3d standing = UpAxisToWorld("y");

  BvhClip out;
  out.joints = rig.joints;
  out.frame_time = rig.frame_time;
  const int64_t n = seq.num_frames();
  out.frames = Eigen::MatrixXd::Zero(n, rig.num_channels());
  const std::vector<int> starts = rig.ChannelStarts();
  const SequenceArrays arrays(seq);
  std::vector<Eigen::Matrix3d> global(nj);
  std::vector<Eigen::Vector3d> position(nj);
  for (int64_t f = 0; f < n; ++f) {
    const BodyFrame body = PoseBody(skeleton, rest, arrays, f);
    const auto target = [&](int rig_joint) { return Eigen::Vector3d(to_rig * body.position[body_of[rig_joint]]); };
    for (int j = 0; j < nj; ++j) {
      const BvhJoint& joint = rig.joints[j];
      const int p = joint.parent;
      const Eigen::Matrix3d parent_global = p < 0 ? Eigen::Matrix3d::Identity() : global[p];
      // Position: below the root every position channel keeps its OFFSET; the
      // root starts on its body joint, or (unmapped, e.g. a floor projection) so
      // that its nearest mapped joints do on average, and is then moved so that
      // all mapped joints do (ShiftRootOntoMappedJoints).
      Eigen::Vector3d x;
      if (p >= 0) {
        x = position[p] + parent_global * joint.offset;
      } else if (body_of[j] >= 0) {
        x = target(j);
      } else {
        x = Eigen::Vector3d::Zero();
        for (const auto& t : driving[j]) x += target(t.rig_joint) - t.rest_vector;
        if (!driving[j].empty()) x /= static_cast<double>(driving[j].size());
      }
      std::vector<BvhChannel> rotation_channels;
      const int col = starts[j];
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        const BvhChannel ch = joint.channels[c];
        if (IsPositionChannel(ch)) {
          out.frames(f, col + c) = p < 0 ? x[BvhChannelAxis(ch)] : joint.offset[BvhChannelAxis(ch)];
        } else {
          rotation_channels.push_back(ch);
        }
      }
      if (p < 0) {
        // Root position channels replace OFFSET components; others stay OFFSET.
        Eigen::Vector3d placed = joint.offset;
        for (BvhChannel ch : joint.channels) {
          if (IsPositionChannel(ch)) placed[BvhChannelAxis(ch)] = x[BvhChannelAxis(ch)];
        }
        x = placed;
      }
      position[j] = x;
      Eigen::Matrix3d wanted = parent_global;  // unmapped: rest rotation
      if (p < 0 && body_of[j] < 0 && driving[j].size() >= 2) {
        // An unmapped root that carries several mapped joints (the Daz-friendly CMU rig's
        // `hip`, above the thighs and the abdomen) turns with the body's pelvis: held at its
        // rest rotation, a body that turns round would get its left and right hips swapped.
        // Its position and rotation depend on each other; two rounds settle them (the final
        // translation comes from ShiftRootOntoMappedJoints anyway).
        const Eigen::Matrix3d reference = rig_from_world * body.global[0] * standing.transpose() * axes.to_world;
        for (int round = 0; round < 2; ++round) {
          std::vector<Eigen::Vector3d> bones;
          for (const auto& t : driving[j]) bones.push_back(target(t.rig_joint) - x);
          wanted = DrivenRotation(reference, driving[j], bones);
          Eigen::Vector3d placed = Eigen::Vector3d::Zero();
          for (const auto& t : driving[j]) placed += target(t.rig_joint) - wanted * t.rest_vector;
          placed /= static_cast<double>(driving[j].size());
          for (size_t c = 0; c < joint.channels.size(); ++c) {
            const BvhChannel ch = joint.channels[c];
            if (IsPositionChannel(ch)) {
              out.frames(f, col + c) = placed[BvhChannelAxis(ch)];
              x[BvhChannelAxis(ch)] = placed[BvhChannelAxis(ch)];
            }
          }
        }
        position[j] = x;
      } else if (body_of[j] >= 0) {
        const Eigen::Matrix3d reference =
            rig_from_world * body.global[body_of[j]] * standing.transpose() * axes.to_world;
        std::vector<Eigen::Vector3d> bones;
        for (const auto& t : driving[j]) bones.push_back(target(t.rig_joint) - target(j));
        wanted = DrivenRotation(reference, driving[j], bones);
      }
      // Channel values, then the rotation they really give (fewer than three
      // rotation channels cannot hold every rotation): children follow that.
      std::vector<double> previous;
      int k = 0;
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        if (!IsPositionChannel(joint.channels[c]) && f > 0) previous.push_back(out.frames(f - 1, col + c));
      }
      const std::vector<double> angles = RotationToBvhAngles(
          parent_global.transpose() * wanted, rotation_channels, f > 0 ? previous.data() : nullptr);
      std::vector<double> values(joint.channels.size(), 0.0);
      for (size_t c = 0; c < joint.channels.size(); ++c) {
        if (!IsPositionChannel(joint.channels[c])) {
          out.frames(f, col + c) = angles[k++];
          values[c] = out.frames(f, col + c);
        }
      }
      global[j] = parent_global * BvhChannelRotation(joint.channels, values.data());
    }
    ShiftRootOntoMappedJoints(rig, starts, body_of, weight_of, target, position, f, &out.frames);
  }
  return out;
}

}  // namespace mdvae
