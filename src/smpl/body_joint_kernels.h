// The body model's rest joints at some betas as plain loops on float64 arrays (their forward
// kinematics: smpl/joint_chain_fk.h). BodyModel::RestJoints computes the same with batched torch ops, which on a 30-frame clip cost far more in per-op
// dispatch than in arithmetic (the per-clip stages of denoising, denoise/observation_clip.h).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace mdvae {

class BodyModel;

// The first `joints` rest joints as an affine function of betas, in metres:
// rest(b) = joint_template + joint_shapedirs . b, in float64 from the body's tensors.
struct RestJointBasis {
  int64_t joints = 0, betas = 0;
  std::vector<int64_t> parents;    // [joints], parents[0] = -1
  std::vector<double> base;        // [joints*3]
  std::vector<double> directions;  // [joints*3*betas] (j, d, k)
  bool round_to_float = false;     // the body computes in float32: round rest joints like it
};
// Throws mdvae::Error("body joints: ...") when the body has fewer than `joints` joints.
RestJointBasis MakeRestJointBasis(const BodyModel& body, int64_t joints);

// rest [joints*3] at betas[0..count) (missing components zero, extra ones ignored); rounded
// to float32 when the body is float32, as BodyModel::RestJoints' values are.
void RestJointsAt(const RestJointBasis& basis, const double* betas, int64_t count, double* rest);
// The same for a betas tensor ([K] or [1,K] float, or undefined / empty: the mean shape),
// first converted to the body's dtype like BodyModel's inputs.
std::vector<double> RestJointsAt(const RestJointBasis& basis, const torch::Tensor& betas);

}  // namespace mdvae
