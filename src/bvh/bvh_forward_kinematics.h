// Forward kinematics of a BvhClip, in the file's own units and axes.
//
// Per joint j with parent p, at one frame:
//   local rotation  L_j = R(c_1) * R(c_2) * R(c_3)  for the rotation channels in
//                   the order listed (degrees; rotations act on column vectors,
//                   child to parent), so "Zrotation Xrotation Yrotation" is Rz*Rx*Ry;
//   local translation t_j = OFFSET, with each position channel REPLACING its
//                   component of the OFFSET (for any joint, not only the root);
//   global          G_j = G_p * L_j,   x_j = x_p + G_p * t_j   (root: G = L, x = t).
// End Sites have identity local rotation and their OFFSET as translation.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "bvh/bvh_clip.h"

namespace mdvae {

struct BvhPose {
  std::vector<Eigen::Matrix3d> local_rotations;   // [J]
  std::vector<Eigen::Matrix3d> global_rotations;  // [J]
  std::vector<Eigen::Vector3d> local_translations;  // [J], OFFSET with position channels applied
  Eigen::Matrix3Xd positions;                     // [3, J] world positions
};

// The rotation of the listed rotation channels (position channels ignored);
// `values` holds one number per channel, in degrees for rotations.
Eigen::Matrix3d BvhChannelRotation(const std::vector<BvhChannel>& channels, const double* values);

// Pose at frame `frame` (0-based); throws mdvae::Error if out of range.
BvhPose BvhPoseAtFrame(const BvhClip& clip, int frame);
// The rest pose: OFFSETs only, every rotation the identity.
BvhPose BvhRestPose(const BvhClip& clip);

// World positions of every joint (End Sites included) for every frame: one
// 3xJ matrix per frame.
std::vector<Eigen::Matrix3Xd> BvhForwardKinematics(const BvhClip& clip);

}  // namespace mdvae
