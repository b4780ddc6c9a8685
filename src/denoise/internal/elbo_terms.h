// The terms of the denoiser's ELBO (seed Sec. 3.2), as LOSSES (negated ELBO terms), each
// summed over time and coordinates and averaged over the batch (dimension 0), like the
// prior's DvaeLoss. Tensors [B,L,O] unless noted; mask is 1 where y is observed.
#pragma once

#include <torch/torch.h>

#include "config/denoiser_config.h"
#include "denoise/motion_denoiser.h"

namespace mdvae {

class BodyModel;

// Sec. 3.2.1, minus the expected log-likelihood of y under N(M(x), v), v ~ IG(alpha, beta):
//   0.5 * sum m * [ E[1/v] (y - M)^2 + E[log v] ],  E[1/v] = alpha/beta,
//   E[log v] = log beta - digamma(alpha)   (kept when full_elbo; the seed drops it),
// dropping the constant 0.5 log(2 pi). Missing entries (m = 0) contribute nothing.
torch::Tensor DataTerm(const torch::Tensor& y, const torch::Tensor& predicted,
                       const torch::Tensor& mask, const InverseGammaParams& noise, bool full_elbo);

// Sec. 3.2.3: sum_t KL(q_phi(z_t|...) || p_theta(z_t|z_{<t}, x0)), the prior module's
// GaussianKl (textbook closed form; the seed's printed version has a sign slip and writes
// sigma for variances, see prior/dvae_loss.h).
torch::Tensor MotionPriorKl(const DenoiserOutput& out);

// KL(IG(a, b) || IG(a0, b0)) elementwise (shape a, scale b; same as the KL of the Gamma
// distributions of 1/v, rates b and b0):
//   (a - a0) psi(a) - lgamma(a) + lgamma(a0) + a0 (log b - log b0) + a (b0 - b) / b.
// With a0 = b0 = lambda/2 this is exactly the seed's printed Sec. 3.2.4 expression; the slip
// there is the index range: the product runs over t = 0..T but the sum is written from t = 1,
// dropping v_0's term. We sum t = 0..T.
torch::Tensor InverseGammaKl(const torch::Tensor& a, const torch::Tensor& b, double a0, double b0);

// Sec. 3.2.4 with the prior IG(lambda/2, lambda/2 * s^2) (s = noise_prior_scale_cm), summed
// over observed coordinates (a missing coordinate has no v in the model), batch mean.
torch::Tensor NoisePriorKl(const InverseGammaParams& noise, const torch::Tensor& mask,
                           const DenoiserConfig& config);

struct DenoiserLossTerms {
  torch::Tensor total;        // data_initial + data_motion + kl_weight * motion_kl + noise_kl
  torch::Tensor data_initial; // t = 0: y_0 vs M(x0 ~ q_omega), trains q_omega
  torch::Tensor data_motion;  // t >= 1: y_t vs M(mu_x(t))
  torch::Tensor motion_kl;
  torch::Tensor noise_kl;
  double kl_weight = 1.0;
};

// The negative ELBO of Sec. 3.1 without the initial-state entropy (dropped, as the seed
// does: it would only inflate q_omega's variance) and the body-shape term (constant).
// kl_weight anneals the motion-prior KL only (seed Sec. 5.2, KL annealing); the noise KL
// keeps weight 1, otherwise v would collapse onto the squared residuals early on.
DenoiserLossTerms DenoiserLoss(const DenoiserOutput& out, const DenoiserBatch& batch,
                               const BodyModel& body, const DenoiserConfig& config,
                               double kl_weight = 1.0);

}  // namespace mdvae
