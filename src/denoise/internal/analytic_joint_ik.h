// The tensor form of kernels/analytic_joint_ik.h (the solve itself, on buffers). Closed-form
// inverse kinematics from 3D body joints: the start of the joint IK
// (denoise/joint_ik.h) and, with zero refinement iterations, the whole IK of regression
// mode. Per frame, walking the kinematic tree from the root:
//  - root rotation: weighted Kabsch of the rest pelvis, hips and spine1 onto the observed
//    ones (the whole observed body when fewer than 3 of those are observed); the pelvis
//    stands at its observation (else where the rigid fit puts it);
//  - a joint with one child: the minimal (swing) rotation taking the rest bone direction,
//    in the parent's posed frame, onto the direction from the joint's FK position to the
//    observed child;
//  - a joint with several children (spine3, the pelvis' subtree roots): rotation-only
//    weighted Kabsch of the rest child offsets onto the observed ones (one observed child:
//    the swing as above);
//  - leaves, and joints whose children are all missing: identity (they keep the parent's
//    orientation). Twists about a bone are unobservable from joints and stay at zero.
// Weights are the visibility mask (0 = no data); the result is finite for any finite input.
// Plain loops over frames (at::parallel_for), not torch ops: a frame is ~100 tiny 3x3
// problems, which eager torch would run as thousands of dispatch-bound ops.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "kernels/analytic_joint_ik.h"

namespace mdvae {

struct AnalyticIkResult {
  torch::Tensor rotations;  // [N,J,3,3] float64 local joint rotations (J = rest joints)
  torch::Tensor trans;      // [N,3] float64 SMPL trans (the model rotates about the pelvis)
};

// parents [J] (parents[0] = -1, parents[j] < j), rest_joints [J,3] (the body's rest joints
// for its betas, metres), joints [N,J,3] metres (finite where weights > 0), weights [N,J]
// (> 0 = observed). root_only: only the root rotation and trans are solved (the same values
// as the full walk); every other joint's rotation is the identity. Throws
// mdvae::Error("analytic IK: ...") for bad shapes or a tree that is not in parent-first order.
AnalyticIkResult AnalyticJointIk(const std::vector<int64_t>& parents, const torch::Tensor& rest_joints,
                                 const torch::Tensor& joints, const torch::Tensor& weights, bool root_only = false);

// The raw runner for the tensor form: at::parallel_for over frames, 64 per task.
FrameRangeRunner IntraOpFrameRunner();

}  // namespace mdvae
