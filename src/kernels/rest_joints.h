// The body model's rest joints at some betas as plain loops on float64 arrays: an affine
// function of the betas (their forward kinematics: kernels/joint_chain_fk.h). LibTorch-free;
// smpl/body_joint_kernels.h builds the basis from a BodyModel, the runtime from the body file.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

// The first `joints` rest joints as an affine function of betas, in metres:
// rest(b) = joint_template + joint_shapedirs . b, in float64 from the body's arrays.
struct RestJointBasis {
  int64_t joints = 0, betas = 0;
  std::vector<int64_t> parents;    // [joints], parents[0] = -1
  std::vector<double> base;        // [joints*3]
  std::vector<double> directions;  // [joints*3*betas] (j, d, k)
  bool round_to_float = false;     // the body computes in float32: round rest joints like it
};

// rest [joints*3] at betas[0..count) (missing components zero, extra ones ignored); rounded
// to float32 when the body is float32, as BodyModel::RestJoints' values are.
void RestJointsAt(const RestJointBasis& basis, const double* betas, int64_t count, double* rest);

}  // namespace mdvae
