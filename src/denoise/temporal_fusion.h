// The temporal fusion on tensors (docs/denoising.md, "Temporal fusion"): the estimate itself,
// its options and its equations are kernels/temporal_fusion.h (LibTorch-free).
#pragma once

#include <torch/torch.h>

#include "kernels/temporal_fusion.h"

namespace mdvae {

// decoded, observed [N,J,3]; mask [N,J] (nonzero = observed); noise_variance [N,J] (one variance
// per joint, the squared units of the joints). Unobserved entries of `observed` and entries whose
// variance is not finite and > 0 are never read (they may hold NaN). Returns [N,J,3] float64.
// Throws mdvae::Error for mismatched shapes or negative / non-finite options.
torch::Tensor TemporalFusion(const torch::Tensor& decoded, const torch::Tensor& observed,
                             const torch::Tensor& mask, const torch::Tensor& noise_variance,
                             const TemporalFusionOptions& options);

}  // namespace mdvae
