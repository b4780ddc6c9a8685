// The Gaussian kernel in time on tensors (motion/'s form of kernels/gaussian_kernel.h, where
// the taps and the buffer form live, LibTorch-free): along dimension 0 (frames), truncated at
// truncate * sigma and renormalised at the clip's ends.
#pragma once

#include <torch/torch.h>

#include "kernels/gaussian_kernel.h"

namespace mdvae {

// Gaussian smoothing along dimension 0 of an [N, ...] tensor (every entry finite). Returns
// float64, same shape.
torch::Tensor GaussianSmoothFrames(const torch::Tensor& values, double sigma_frames,
                                   double truncate = kDefaultGaussianTruncate);

}  // namespace mdvae
