// BodySkeleton: the joint tree of an SMPL-family body, reduced to what joint
// fitting needs. Rest joints are linear in the shape coefficients,
//   J(b) = joint_template + joint_shapedirs . b,
// so a Ceres cost can evaluate them for any scalar type (see body_skeleton_fk.h)
// without the mesh. Only the 22 body joints (0..21) are kept: SMPL's hand joints
// 22/23 never move joints 0..21.
// LibTorch-free: built from plain arrays here, from LibTorch tensors by fitting/body_skeleton.h.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

// Betas a fit optimises (a compile-time size for Ceres parameter blocks). A model with
// more keeps the rest at zero; one with fewer gets zero shape directions.
constexpr int kFitBetas = 16;
// Joints fitted (root + 21 body joints) and their axis-angle parameters.
constexpr int kFitJoints = 22;
constexpr int kPoseParams = 3 * kFitJoints;        // 66
// One frame's parameter block: pose (66, joint 0 = world root orientation) | trans (3).
constexpr int kFrameParams = kPoseParams + 3;      // 69

struct BodySkeleton {
  std::vector<int> parents;              // [kFitJoints], parents[0] = -1
  std::vector<double> joint_template;    // [kFitJoints * 3], metres, y up
  std::vector<double> joint_shapedirs;   // [kFitJoints * 3 * kFitBetas], (j, axis, beta)
  int64_t model_num_betas = 0;           // betas of the source model (output length)
};

// From rest joints [J*3] and their shape directions [J*3*B] (row-major (j, axis, beta),
// float64) and the model's parents; J >= 22. Throws mdvae::Error if the sizes disagree or
// joints 0..21 are not a tree rooted at 0.
BodySkeleton MakeBodySkeleton(const std::vector<double>& joint_template, const std::vector<double>& joint_shapedirs,
                              int64_t num_joints, int64_t num_betas, const std::vector<int64_t>& parents);

// Rest joints [kFitJoints*3] for betas [kFitBetas] (plain doubles).
std::vector<double> SkeletonRestJoints(const BodySkeleton& skeleton, const double* betas);

}  // namespace mdvae
