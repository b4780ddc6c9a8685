#include "bvh/bvh_forward_kinematics.h"

#include <cmath>
#include <string>

#include "common/error.h"
#include "kernels/axis_rotation.h"

namespace mdvae {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

void CheckClipShape(const BvhClip& clip) {
  if (clip.frames.cols() != clip.num_channels()) {
    throw MakeError("BvhClip", "frames have ", clip.frames.cols(), " columns but the joints have ",
                    clip.num_channels(), " channels");
  }
  for (int j = 0; j < clip.num_joints(); ++j) {
    const int p = clip.joints[j].parent;
    if (p >= j || (p < 0 && j > 0)) {
      throw MakeError("BvhClip", "joint '", clip.joints[j].name,
                      "' must follow its parent (one root, parents first)");
    }
  }
}

// Fills pose for the channel values `row` (one number per channel, or null for
// the rest pose). `row_stride` steps between consecutive channels (column-major
// frames have stride N).
void ComputePose(const BvhClip& clip, const std::vector<int>& starts, const double* row,
                 Eigen::Index row_stride, BvhPose* pose) {
  const int J = clip.num_joints();
  pose->local_rotations.resize(J);
  pose->global_rotations.resize(J);
  pose->local_translations.resize(J);
  pose->positions.resize(3, J);
  for (int j = 0; j < J; ++j) {
    const BvhJoint& joint = clip.joints[j];
    Eigen::Vector3d t = joint.offset;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    if (row != nullptr) {
      const double* v = row + starts[j] * row_stride;
      for (size_t k = 0; k < joint.channels.size(); ++k) {
        const BvhChannel c = joint.channels[k];
        const double value = v[static_cast<Eigen::Index>(k) * row_stride];
        if (IsPositionChannel(c)) {
          t[BvhChannelAxis(c)] = value;
        } else {
          r = r * AxisRotation(BvhChannelAxis(c), value * kDegToRad);
        }
      }
    }
    pose->local_rotations[j] = r;
    pose->local_translations[j] = t;
    if (joint.parent < 0) {
      pose->global_rotations[j] = r;
      pose->positions.col(j) = t;
    } else {
      const Eigen::Matrix3d& gp = pose->global_rotations[joint.parent];
      pose->global_rotations[j] = gp * r;
      pose->positions.col(j) = pose->positions.col(joint.parent) + gp * t;
    }
  }
}

}  // namespace

Eigen::Matrix3d BvhChannelRotation(const std::vector<BvhChannel>& channels, const double* values) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (size_t k = 0; k < channels.size(); ++k) {
    if (!IsPositionChannel(channels[k])) r = r * AxisRotation(BvhChannelAxis(channels[k]), values[k] * kDegToRad);
  }
  return r;
}

BvhPose BvhPoseAtFrame(const BvhClip& clip, int frame) {
  CheckClipShape(clip);
  if (frame < 0 || frame >= clip.num_frames()) {
    throw MakeError("BvhClip", "frame ", frame, " out of range [0, ", clip.num_frames(), ")");
  }
  BvhPose pose;
  ComputePose(clip, clip.ChannelStarts(), clip.frames.data() + frame, clip.frames.rows(), &pose);
  return pose;
}

BvhPose BvhRestPose(const BvhClip& clip) {
  CheckClipShape(clip);
  BvhPose pose;
  ComputePose(clip, clip.ChannelStarts(), nullptr, 1, &pose);
  return pose;
}

std::vector<Eigen::Matrix3Xd> BvhForwardKinematics(const BvhClip& clip) {
  CheckClipShape(clip);
  const std::vector<int> starts = clip.ChannelStarts();
  std::vector<Eigen::Matrix3Xd> positions(clip.num_frames());
  BvhPose pose;  // reused scratch
  for (int f = 0; f < clip.num_frames(); ++f) {
    ComputePose(clip, starts, clip.frames.data() + f, clip.frames.rows(), &pose);
    positions[f] = pose.positions;
  }
  return positions;
}

}  // namespace mdvae
