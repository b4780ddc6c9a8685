// Forward kinematics of a BodySkeleton's 22 joints for any scalar type, so that
// ceres::AutoDiffCostFunction can differentiate it (T = double or ceres::Jet).
// Matches BodyModel::Forward's joints (SMPL): the root rotates about its own rest
// joint, G_j = G_parent(j) * [R_j | J_j - J_parent(j)], world joint = G_j.t + trans.
// pose[0..2] is the world root orientation (it carries the y-up model -> z-up world turn).
#pragma once

#include <ceres/rotation.h>

#include "bodyfit/body_skeleton.h"
#include "kernels/joint_chain_fk.h"

namespace mdvae {

// rest: [kFitJoints*3] rest joints (scalar R: double or T); pose: [kPoseParams]
// axis-angle; trans: [3]; joints: [kFitJoints*3] world positions out.
template <typename T, typename R>
void PoseSkeletonJoints(const std::vector<int>& parents, const R* rest, const T* pose,
                        const T* trans, T* joints) {
  T local[kFitJoints * 9], global[kFitJoints * 9];  // row-major
  for (int j = 0; j < kFitJoints; ++j) {
    ceres::AngleAxisToRotationMatrix(pose + 3 * j, ceres::RowMajorAdapter3x3(local + 9 * j));
  }
  ChainJointPositions(parents, kFitJoints, rest, local, trans, joints, global);
}

// Rest joints [kFitJoints*3] = template + shapedirs . betas ([kFitBetas]).
template <typename T>
void SkeletonRestJointsT(const BodySkeleton& s, const T* betas, T* rest) {
  for (int i = 0; i < kFitJoints * 3; ++i) {
    T v = T(s.joint_template[i]);
    const double* dir = &s.joint_shapedirs[i * kFitBetas];
    for (int b = 0; b < kFitBetas; ++b) v += dir[b] * betas[b];
    rest[i] = v;
  }
}

// The whole chain: betas -> rest joints -> posed world joints.
template <typename T>
void BodySkeletonForward(const BodySkeleton& s, const T* betas, const T* pose, const T* trans,
                         T* joints) {
  T rest[kFitJoints * 3];
  SkeletonRestJointsT(s, betas, rest);
  PoseSkeletonJoints(s.parents, rest, pose, trans, joints);
}

}  // namespace mdvae
