#include "denoise/variance_fusion.h"

namespace mdvae {

torch::Tensor InverseGammaMean(const torch::Tensor& alpha, const torch::Tensor& beta) {
  return beta / (alpha - 1.0);
}

torch::Tensor FuseEstimate(const torch::Tensor& decoded, const torch::Tensor& observed,
                           const torch::Tensor& mask, const torch::Tensor& noise_variance,
                           double decoder_variance) {
  const auto fused = (noise_variance * decoded + decoder_variance * observed) /
                     (noise_variance + decoder_variance);
  return torch::where(mask > 0, fused, decoded);
}

}  // namespace mdvae
