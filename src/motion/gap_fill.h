// The one gap fill of the project: per point and coordinate, linear in time between the
// observed frames either side of a gap, held from the nearest observed frame before the first
// and after the last. The smoothing baseline, the denoiser's observation preparation, its
// canonical-frame smoothing and the temporal fusion's residual bridge all fill with it, so a
// gap means the same thing in each.
// The tensor form; the fill itself is kernels/gap_fill.h (LibTorch-free).
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "kernels/gap_fill.h"

namespace mdvae {

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry; a non-finite entry is
// never observed). Returns the filled [N,J,3] float64 copy (FillGapsLinear). Throws
// mdvae::Error for a shape other than [N,J,3] or a mask of another shape.
torch::Tensor InterpolateMissingJoints(const torch::Tensor& joints, const torch::Tensor& observed);

}  // namespace mdvae
