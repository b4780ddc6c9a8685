// Stage 2 of retargeting: every frame's pose (axis-angle of joints 0..21, joint 0
// the world root orientation) and translation with the betas fixed. Each frame is
// warm-started from the previous one. The frames are split into chunks that
// start at shape-stage frames and run on separate threads; a chunk's first
// frame is solved from its shape-stage pose and from a rigid alignment, and
// keeps the lower cost.
#pragma once

#include <string>
#include <vector>

#include "bodyfit/fit_targets.h"
#include "fitting/internal/shape_fit.h"

namespace mdvae {

struct PoseFitResult {
  std::vector<FrameParams> params;  // [N]
  std::string report;               // BriefReport of the first frame + totals
};

PoseFitResult FitPoses(const BodySkeleton& skeleton, const double* betas,
                       const FitTargets& targets, const ShapeFitResult& shape,
                       const FitOptions& options);

}  // namespace mdvae
