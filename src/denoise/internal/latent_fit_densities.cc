#include "denoise/internal/latent_fit_densities.h"

namespace mdvae {

torch::Tensor StudentTNegLogLikelihood(const torch::Tensor& r, const torch::Tensor& mask, double lambda,
                                       double scale_cm) {
  const auto observed = mask > 0;
  // Zero the residual first as well: where() alone would still send NaN * 0 into the backward pass.
  const auto safe = torch::where(observed, r, torch::zeros_like(r));
  const auto per = 0.5 * (lambda + 1.0) * torch::log1p(safe.square() / (lambda * scale_cm * scale_cm));
  return torch::where(observed, per, torch::zeros_like(per));
}

torch::Tensor StudentTPosteriorNoiseMean(const torch::Tensor& r, double lambda, double scale_cm) {
  return (lambda * scale_cm * scale_cm + r.square()) / (lambda - 1.0);
}

torch::Tensor GaussianNegLogDensity(const torch::Tensor& z, const torch::Tensor& mu,
                                    const torch::Tensor& logvar) {
  return 0.5 * (logvar + (z - mu).square() * torch::exp(-logvar));
}

}  // namespace mdvae
