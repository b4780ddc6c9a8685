// The one tensor-shape string of the project's error messages, in the form LibTorch prints
// `sizes()` ("[2, 4]"), so that a message reads the same whichever of the two produced it.
#pragma once

#include <torch/torch.h>

#include <string>

namespace mdvae {

// "[2, 4]", "[]" for a 0-d tensor, or "undefined" for an undefined one.
std::string ShapeString(const torch::Tensor& t);

}  // namespace mdvae
