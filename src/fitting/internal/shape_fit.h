// Stage 1 of retargeting: the body shape. Betas are fitted jointly with the pose
// and translation of a few evenly spaced frames (each started from a rigid
// alignment), with a small Gaussian prior on the betas.
#pragma once

#include <string>
#include <vector>

#include "bodyfit/fit_targets.h"

namespace mdvae {

struct ShapeFitResult {
  std::array<double, kFitBetas> betas{};
  std::vector<int> frames;           // frame indices used, ascending, first 0 and last N-1
  std::vector<FrameParams> params;   // fitted pose|trans of each of those frames
  std::string report;                // Ceres BriefReport
};

// Indices of `count` evenly spaced frames of `num_frames` (all if fewer).
std::vector<int> EvenlySpacedFrames(int num_frames, int count);

// Betas minimising the shape stage's cost with the poses of `frames` fixed at
// `params`: the rest joints, and so the posed joints, are linear in the betas,
// so this is a 16x16 linear solve; the Huber kernel enters as weights from the
// residuals at `current_betas` (one reweighted step), the beta prior as is.
std::array<double, kFitBetas> LinearShapeFit(const BodySkeleton& skeleton,
                                             const FitTargets& targets,
                                             const std::vector<int>& frames,
                                             const std::vector<FrameParams>& params,
                                             const double* current_betas,
                                             const FitOptions& options);

// Rigid starts, per-frame poses, `shape_alternations` rounds of LinearShapeFit
// + per-frame poses, then the joint (betas + poses) Ceres solve.
ShapeFitResult FitShape(const BodySkeleton& skeleton, const FitTargets& targets,
                        const FitOptions& options);

}  // namespace mdvae
