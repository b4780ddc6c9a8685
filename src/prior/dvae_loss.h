// Motion-DVAE training loss (seed Sec. 1.3, Eq. 4):
//   L = L_rec + kl_weight * L_KL + reg_weight * L_reg
// Every term is summed over time steps and features and averaged over the
// batch (dimension 0), so the terms are on the scale of one window's ELBO.
#pragma once

#include <functional>

#include <torch/torch.h>

#include "prior/motion_dvae.h"

namespace mdvae {

// Eq. (3)-(4): L_rec = sum_t ||mu_x(t) - x_t||^2 (the Gaussian negative
// log-likelihood with identity covariance, up to a constant and a factor 1/2
// that the seed drops). mu_x, x: [B,T,D] (or [B,...]).
torch::Tensor ReconstructionLoss(const torch::Tensor& mu_x, const torch::Tensor& x);

// KL(N(mu_q, exp(logvar_q)) || N(mu_p, exp(logvar_p))) for diagonal Gaussians,
// the textbook closed form:
//   0.5 * sum( logvar_p - logvar_q + (exp(logvar_q) + (mu_q - mu_p)^2) / exp(logvar_p) - 1 )
// summed over every non-batch dimension, averaged over the batch.
// (The seed's printed form, supplementary Sec. 3, writes sigma where a variance
// is meant and carries a leading -1/2, a sign slip: a KL is never negative.
// This is the correct closed form.)
// The same closed form per entry, unsummed (same shape as the inputs): e.g. the KL of
// each latent dimension at each frame (`mdvae reconstruct`).
torch::Tensor GaussianKlPerEntry(const torch::Tensor& mu_q, const torch::Tensor& logvar_q,
                                 const torch::Tensor& mu_p, const torch::Tensor& logvar_p);
torch::Tensor GaussianKl(const torch::Tensor& mu_q, const torch::Tensor& logvar_q,
                         const torch::Tensor& mu_p, const torch::Tensor& logvar_p);

// M_beta applied to states: states [N,D] -> vertices [N,V,3] (may be left
// undefined to use joints only) and joints [N,J,3].
struct BodyPoints {
  torch::Tensor vertices;
  torch::Tensor joints;
};
using StateToBody = std::function<BodyPoints(const torch::Tensor& states)>;

// Sec. 1.3: L_reg = sum_t ||M(mu_x(t)) - M(x_t)||^2 over mesh vertices and
// joints (both squared errors added), averaged over the batch. mu_x, x: [B,T,D].
torch::Tensor SmplRegulariserLoss(const torch::Tensor& mu_x, const torch::Tensor& x,
                                  const StateToBody& body);

struct DvaeLossTerms {
  torch::Tensor total;
  torch::Tensor reconstruction;
  torch::Tensor kl;
  torch::Tensor regulariser;  // zero when no body function is given
  double kl_weight = 1.0;
};

struct DvaeLossOptions {
  double kl_weight = 1.0;   // KL annealing: see KlAnnealingWeight (prior/internal/training_schedule.h)
  double reg_weight = 1.0;  // the seed weighs the three terms equally
  StateToBody body;         // empty: no SMPL regulariser
};

// window: the [B,T+1,D] input of Forward; its frames 1..T are the targets.
DvaeLossTerms DvaeLoss(const DvaeOutput& out, const torch::Tensor& window,
                       const DvaeLossOptions& options);

}  // namespace mdvae
