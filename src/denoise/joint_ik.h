// Per-frame inverse kinematics from (noisy, partly missing) 3D body joints to SMPL
// parameters, batched over frames in LibTorch: the denoiser's encoder reads DVAE states,
// so joint observations must become states first.
//
// Why not fitting/pose_fit.h (the Ceres BVH retargeter)? Its targets carry one weight per
// mapped joint for the whole take, not a per-frame visibility mask, and it fits frames one
// by one; here every frame is independent and masked, so one batched torch problem is
// simpler. Method: a weighted rigid (Kabsch) fit of the rest joints starts each frame's root
// rotation and translation, then LBFGS refines root + 21 body rotations (6D, Gram-Schmidt,
// smooth everywhere) and trans on
//   sum_masked ||FK(theta) - y||^2 [cm^2] + pose_prior_weight * sum ||r6_body - r6_identity||^2
// The small prior fixes the bone twists that joint positions cannot observe.
#pragma once

#include <torch/torch.h>

#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

struct JointIkOptions {
  int iterations = 150;           // LBFGS iterations per chunk (0.6 mm on clean joints in the tests)
  double pose_prior_weight = 0.5; // per unit^2 of a body joint's 6D deviation from identity
  int64_t chunk_frames = 2048;
};

// joints [N,22,3] metres world (filled, finite), mask [N,22] (bool; 0 = no data term),
// betas [B] float64 or undefined (mean shape). Returns root_orient, pose_body, trans
// (float64), betas (as given or empty), fps, no hands. Throws for bad shapes.
MotionSequence FitJointsIk(const BodyModel& body, const torch::Tensor& joints,
                           const torch::Tensor& mask, const torch::Tensor& betas, double fps,
                           const JointIkOptions& options = {});

// The weighted rigid start: rotation [N,3,3] and SMPL trans [N,3] mapping the rest joints
// (rest [22,3]) onto joints [N,22,3] with weights [N,22]. SMPL rotates about the pelvis, so
// trans = t_rigid + R J_0 - J_0.
void RigidStart(const torch::Tensor& rest, const torch::Tensor& joints, const torch::Tensor& weights,
                torch::Tensor* rotation, torch::Tensor* trans);

}  // namespace mdvae
