// The densities of the per-clip latent fit (`mdvae denoise --mode optimize`, docs/denoising.md
// "Optimisation mode"), as negative log densities with their constants dropped. All act
// elementwise; the caller sums. Units: residuals in cm, the noise prior's scale in cm.
#pragma once

#include <torch/torch.h>

namespace mdvae {

// Noise term (seed Sec. 3.2.4) integrated out: with y = M(x) + e, e | v ~ N(0, v) and
// v ~ IG(lambda/2, lambda s^2 / 2), the marginal of e is Student-t with lambda degrees of
// freedom and scale s, so per observed coordinate
//   -log p(r) = (lambda + 1)/2 * log(1 + r^2 / (lambda s^2)) + const.
// mask (same shape as r, > 0 = observed): a masked entry contributes exactly 0 whatever r holds
// (where(), so a NaN under a 0 mask reaches neither the value nor the gradient).
torch::Tensor StudentTNegLogLikelihood(const torch::Tensor& r, const torch::Tensor& mask, double lambda,
                                       double scale_cm);

// E[v | r] under the same model: the posterior of v is IG(lambda/2 + 1/2, lambda s^2/2 + r^2/2),
// so E[v | r] = (lambda s^2 + r^2) / (lambda - 1) (finite for lambda > 1). Used for the
// fusion of Eq. 11 and the output's noise_variance, in cm^2.
torch::Tensor StudentTPosteriorNoiseMean(const torch::Tensor& r, double lambda, double scale_cm);

// Motion prior term (seed Eq. 5): -log p_theta(z_t | z_{1:t-1}, x0) of a diagonal Gaussian
// N(mu_p, exp(logvar_p)) = 0.5 * (logvar_p + (z - mu_p)^2 exp(-logvar_p)) + const.
torch::Tensor GaussianNegLogDensity(const torch::Tensor& z, const torch::Tensor& mu,
                                    const torch::Tensor& logvar);

}  // namespace mdvae
