// LibTorch modules' weights as the plain float32 arrays the lean inference layers are built
// from (nn/weight_array.h, nn/inference_layers.h).
#pragma once

#include <torch/torch.h>

#include "nn/weight_array.h"

namespace mdvae {

// A float32 copy of t (any float dtype, CPU); an undefined tensor gives an empty array.
WeightArray WeightArrayOf(const torch::Tensor& t);
// Every parameter and buffer of `module` by its full name.
NamedWeights NamedWeightsOf(const torch::nn::Module& module);

}  // namespace mdvae
