// The baseline every denoiser must beat: a Gaussian temporal smoother of the observed joints.
// Missing entries (mask 0 or not finite) are first filled by motion/gap_fill.h's linear
// interpolation, then each trajectory is convolved with motion/gaussian_kernel.h's kernel of
// sigma_frames frames (truncated at truncate * sigma, renormalised at the clip's ends).
#pragma once

#include <torch/torch.h>

#include "motion/gaussian_kernel.h"

namespace mdvae {

struct GaussianSmootherOptions {
  double sigma_frames = 2.0;                    // kernel width in frames; tune it on a validation split
  double truncate = kDefaultGaussianTruncate;  // kernel half-width in sigmas
};

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry). Returns [N,J,3] float64,
// finite wherever the joint is observed at least once (a joint never observed stays NaN).
// Throws mdvae::Error for bad shapes or sigma_frames <= 0.
torch::Tensor GaussianSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                   const GaussianSmootherOptions& options = {});

}  // namespace mdvae
