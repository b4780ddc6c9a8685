// Body shape from observed joints on tensors; the fit, its options and why are
// kernels/shape_from_joints.h (LibTorch-free).
#pragma once

#include <torch/torch.h>

#include "kernels/shape_from_joints.h"

namespace mdvae {

class BodyModel;

// joints [N,22,3] metres (filled; any frame order), mask [N,22] bool (a bone counts in the
// frames where both its ends are observed; a bone never observed has no term) ->
// betas [body.num_betas()] float64. Throws mdvae::Error("shape from joints: ...") for wrong shapes
// or a body with fewer than 22 joints.
torch::Tensor FitBetasToBoneLengths(const BodyModel& body, const torch::Tensor& joints,
                                    const torch::Tensor& mask, const ShapeFromJointsOptions& options = {});

}  // namespace mdvae
