#include "fitting/sequence_to_bvh.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>

#include "bodyfit/body_bvh.h"
#include "bvh/bvh_forward_kinematics.h"
#include "common/error.h"
#include "fitting/internal/builtin_joint_maps.h"
#include "fitting/bvh_retargeter.h"
#include "fitting/joint_map.h"
#include "motion/resample.h"

namespace mdvae {
namespace {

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

BvhClip SequenceToBodyBvh(const MotionSequence& seq, const BodySkeleton& skeleton) {
  ValidateSequence(seq, "sequence");
  return BodyPoseToBvh(MotionArraysOf(seq), seq.fps, skeleton);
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
  const MotionArrays pose = MotionArraysOf(seq);
  const std::array<double, kFitBetas> betas = FitBetasOf(pose.betas);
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
  std::vector<Eigen::Matrix3d> global(nj);
  std::vector<Eigen::Vector3d> position(nj);
  for (int64_t f = 0; f < n; ++f) {
    const BodyFramePose body = PoseBodyFrame(skeleton, rest, pose, f);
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
