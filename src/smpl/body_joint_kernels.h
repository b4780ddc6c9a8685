// The body model's rest joints at some betas as plain loops on float64 arrays (their forward
// kinematics: kernels/joint_chain_fk.h). BodyModel::RestJoints computes the same with batched torch ops, which on a 30-frame clip cost far more in per-op
// dispatch than in arithmetic (the per-clip stages of denoising, denoise/observation_clip.h).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "kernels/rest_joints.h"

namespace mdvae {

class BodyModel;

// Throws mdvae::Error("body joints: ...") when the body has fewer than `joints` joints.
RestJointBasis MakeRestJointBasis(const BodyModel& body, int64_t joints);

// RestJointsAt (kernels/rest_joints.h) for a betas tensor ([K] or [1,K] float, or undefined / empty: the mean shape),
// first converted to the body's dtype like BodyModel's inputs.
std::vector<double> RestJointsAt(const RestJointBasis& basis, const torch::Tensor& betas);

}  // namespace mdvae
