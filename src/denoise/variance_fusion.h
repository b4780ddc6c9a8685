// The final estimate of the seed's Sec. 4 (Eq. 11): the posterior mean of x_t given the
// decoded mean and the observation, coordinate by coordinate,
//   x_hat = (v * M(mu_x) + sigma_x^2 * y) / (v + sigma_x^2),
// with v the noise variance (here E[v] = beta / (alpha - 1) under q_gamma, alpha > 1) and
// sigma_x^2 the decoder variance (1 in state units = 1 cm^2). The seed's printed Eq. 11
// drops sigma_x^2 (= 1, so its "+ 1" is sigma_x^2) and indexes the decoded mean with
// z_{1:t-1} where the derivation above it has z_{1:t}. Where the mask is 0 there is no
// observation and x_hat = M(mu_x).
#pragma once

#include <torch/torch.h>

namespace mdvae {

// E[v] of IG(alpha, beta): beta / (alpha - 1).
torch::Tensor InverseGammaMean(const torch::Tensor& alpha, const torch::Tensor& beta);

// decoded, observed, mask, noise_variance: same shape. Returns x_hat.
torch::Tensor FuseEstimate(const torch::Tensor& decoded, const torch::Tensor& observed,
                           const torch::Tensor& mask, const torch::Tensor& noise_variance,
                           double decoder_variance = 1.0);

}  // namespace mdvae
