// Levenberg-Marquardt on one frame of FitBodyToJoints (bodyfit/body_joint_fit.h) when the fit
// has no temporal term: each frame's cost (BodyJointFrameAnalyticCost: data + plausibility) is
// then a problem of its own in 69 parameters, and a 69 x 69 normal-equation solve per frame
// replaces Ceres's conjugate gradients over the whole clip. The normal equations are built
// from the Jacobian's sparsity (joint j's rows depend only on its ancestors' rotations and the
// translation), so forming them costs ~20k multiply-adds instead of 129 x 69^2, and factored
// along the tree (bodyfit/internal/tree_block_cholesky.h). Measured: docs/denoising.md
// ("Export fit").
#pragma once

#include <memory>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/internal/body_joint_fit_costs.h"

namespace mdvae {

struct FrameSolveOptions {
  int max_iterations = 2;            // iterations tried (accepted or not), as Ceres counts them
  double function_tolerance = 1e-4;  // stop when an accepted step lowers the cost by less than this share
  int chord_steps = 0;               // after each accepted iteration, steps reusing its factorisation
};

struct FrameSolveSummary {
  int iterations = 0;
  int chord_steps = 0;  // accepted chord steps
  double initial_cost = 0;  // 0.5 |r|^2 at the start
  double final_cost = 0;    // the same at the result
};

// Minimises 0.5 |r(x)|^2 of one frame's cost over its 69 parameters (pose | trans) from x. One
// solver serves every frame of a skeleton (its buffers are reused; not thread-safe).
class FrameLevenbergMarquardt {
 public:
  // For the frames of `cost`'s skeleton (its parents and which rows each rotation moves).
  explicit FrameLevenbergMarquardt(const BodyJointFrameAnalyticCost& cost);
  ~FrameLevenbergMarquardt();

  // The result is never costlier than the start.
  FrameSolveSummary Solve(const BodyJointFrameAnalyticCost& cost, const FrameSolveOptions& options, double* x);

 private:
  struct Workspace;
  std::unique_ptr<Workspace> w_;
};

}  // namespace mdvae
