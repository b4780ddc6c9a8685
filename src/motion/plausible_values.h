// The tensor forms of kernels/plausible_values.h (the bounds and why).
#pragma once

#include <torch/torch.h>

#include <string>

#include "kernels/plausible_values.h"

namespace mdvae {

// positions [N,...] in metres: CheckCoordinatesWithinReach on its frames (numbered from
// first_frame: a slice of a longer clip names the clip's frame).
void CheckCoordinatesWithinReach(const torch::Tensor& positions, const std::string& name,
                                 const std::string& where, int64_t first_frame = 0);

// betas (any shape): CheckBetasPlausible on its entries.
void CheckBetasPlausible(const torch::Tensor& betas, const std::string& name, const std::string& where);

}  // namespace mdvae
