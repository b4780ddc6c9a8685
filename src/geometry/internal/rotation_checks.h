// Argument checks shared by the rotation functions: a wrong shape or dtype is
// a caller's mistake that must surface as a one-line mdvae::Error.
#pragma once

#include <torch/torch.h>

#include <initializer_list>
#include <string>

namespace mdvae {

// Throws "<fn>: expected a floating-point tensor of shape [...,3,3], got [2, 4]"
// unless `t` is float32/float64 and its trailing sizes equal `last`.
void CheckLastDims(const torch::Tensor& t, std::initializer_list<int64_t> last,
                   const std::string& fn);

}  // namespace mdvae
