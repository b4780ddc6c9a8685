// The input and knobs shared by the shape and pose fits: target joint positions
// per frame (world, z up, metres), which body joint each target is, and weights.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/joint_fit_cost.h"

namespace mdvae {

using FrameParams = std::array<double, kFrameParams>;  // pose (66) | trans (3)

struct FitTargets {
  std::vector<Eigen::Matrix3Xd> frames;  // [N] of 3 x M
  std::vector<int> body_joint;           // [M] 0..21
  std::vector<double> weight;            // [M] > 0
  int num_frames() const { return static_cast<int>(frames.size()); }
  int num_targets() const { return static_cast<int>(body_joint.size()); }
};

struct FitOptions {
  double huber_delta = 0.05;         // metres: residuals beyond count linearly
  double pose_prior_weight = 1e-5;   // per rad^2 of each body-joint axis-angle component
  double beta_prior_weight = 2.5e-5; // per unit^2 of each beta
  int shape_frames = 20;             // frames (evenly spaced) the shape stage uses
  int shape_max_iterations = 100;
  int shape_alternations = 2;        // linear beta solve + per-frame poses before the joint solve
  int frame_max_iterations = 30;     // pose stage: chunk starts (x2) and shape-stage warm starts
  int warm_frame_max_iterations = 30;      // pose stage: frames warm-started from the previous one
  double frame_function_tolerance = 1e-10; // relative cost change that stops a solve (both stages)
  // Pose stage, warm-started frames: the relative cost change that stops one,
  // i.e. "stop once the cost stops falling" (warm_frame_max_iterations only caps it).
  double warm_frame_function_tolerance = 1e-10;
  int num_threads = 2;               // pose stage: frames split in this many chunks
  bool log_summaries = true;         // one Ceres BriefReport per stage (LOG(INFO))
};

// The solver budget for real takes (import-bvh, build-dataset, the bench): they
// never fit exactly, so a relative cost change ("the cost stopped falling")
// ends each solve: 3e-3 for the shape solve and chunk starts, 1e-3 for
// warm-started frames; 10 shape frames, one linear-shape round, iteration caps
// 50 (shape) and 20 (frame) that converged solves stay under. Residuals on the
// committed takes are unchanged (+-0.05 mm) vs the former fixed caps
// (15 shape / 5 frame iterations, which the shape solve always hit).
FitOptions RealTakeFitOptions();

// What the cost functors fit (targets, weights, robust loss, pose prior); keeps a pointer to `skeleton`.
JointFitSetup MakeJointFitSetup(const BodySkeleton& skeleton, const FitTargets& targets,
                                const FitOptions& options);

// A starting frame: zero body pose, root orientation and translation from a
// weighted rigid (Kabsch) alignment of the rest joints (betas) to the targets of
// `frame`, using torso joints when at least 3 are mapped (all targets otherwise).
FrameParams RigidAlignFrame(const BodySkeleton& skeleton, const double* betas,
                            const FitTargets& targets, int frame);

// World joints [kFitJoints*3] of one frame (plain double forward kinematics).
std::array<double, kFitJoints * 3> FrameJoints(const BodySkeleton& skeleton, const double* betas,
                                               const FrameParams& params);

}  // namespace mdvae
