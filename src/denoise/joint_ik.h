// Per-frame inverse kinematics from (noisy, partly missing) 3D body joints to SMPL
// parameters, batched over frames in LibTorch: the denoiser's encoder reads DVAE states,
// so joint observations must become states first.
//
// Why not fitting/internal/pose_fit.h (the Ceres BVH retargeter)? Its targets carry one weight per
// mapped joint for the whole take, not a per-frame visibility mask, and it fits frames one
// by one; here every frame is independent and masked, so one batched torch problem is
// simpler. Method: the closed-form tree walk of denoise/internal/analytic_joint_ik.h gives every
// frame's root, 21 body rotations and trans; optionally LBFGS then refines them (6D,
// Gram-Schmidt, smooth everywhere) on
//   sum_masked ||FK(theta) - y||^2 [cm^2] + pose_prior_weight * sum ||r6_body - r6_identity||^2
// The small prior keeps the bone twists that joint positions cannot observe near zero.
// The analytic start is exact on clean joints of the same skeleton. On noisy ones the
// least-squares refinement lowers the IK's joint error (4 cm noise: 63.6 mm -> 45.5 mm at 20
// iterations, docs/denoising.md "Speed") at ~300x the cost, so by default (iterations = 0)
// regression mode and fine-tuning run without it; both must use the same setting.
#pragma once

#include <torch/torch.h>

#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

struct JointIkOptions {
  // LBFGS refinement iterations per chunk after the analytic start; 0 = analytic IK only.
  int iterations = 0;
  double pose_prior_weight = 0.5; // per unit^2 of a body joint's 6D deviation from identity
  int64_t chunk_frames = 2048;
};

// joints [N,22,3] metres world (filled, finite), mask [N,22] (bool; 0 = no data term),
// betas [B] float64 or undefined (mean shape). Returns root_orient, pose_body, trans
// (float64), betas (as given or empty), fps, no hands. Throws for bad shapes.
MotionSequence FitJointsIk(const BodyModel& body, const torch::Tensor& joints,
                           const torch::Tensor& mask, const torch::Tensor& betas, double fps,
                           const JointIkOptions& options = {});

// The root alone (what a window's canonical frame needs): the analytic IK's root rotation
// [N,3,3] and SMPL trans [N,3] (float64), the same values as FitJointsIk with 0 iterations
// gives, without solving the other joints. Same inputs and errors as FitJointsIk.
struct RootIk {
  torch::Tensor rotation;
  torch::Tensor trans;
};
RootIk FitRootIk(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask,
                 const torch::Tensor& betas);

// The weighted rigid start: rotation [N,3,3] and SMPL trans [N,3] mapping the rest joints
// (rest [22,3]) onto joints [N,22,3] with weights [N,22]. SMPL rotates about the pelvis, so
// trans = t_rigid + R J_0 - J_0.
void RigidStart(const torch::Tensor& rest, const torch::Tensor& joints, const torch::Tensor& weights,
                torch::Tensor* rotation, torch::Tensor* trans);

}  // namespace mdvae
