#include "denoise/internal/elbo_terms.h"

#include <cmath>

#include "denoise/state_joints.h"
#include "prior/dvae_loss.h"

namespace mdvae {
namespace {

torch::Tensor BatchMean(const torch::Tensor& per_entry) {
  return per_entry.reshape({per_entry.size(0), -1}).sum(1).mean();
}

}  // namespace

torch::Tensor DataTerm(const torch::Tensor& y, const torch::Tensor& predicted,
                       const torch::Tensor& mask, const InverseGammaParams& noise, bool full_elbo) {
  auto per = (noise.alpha / noise.beta) * (y - predicted).square();
  if (full_elbo) per = per + torch::log(noise.beta) - torch::digamma(noise.alpha);
  // where() rather than a product so that a non-finite value under a 0 mask cannot leak.
  return 0.5 * BatchMean(torch::where(mask > 0, per, torch::zeros_like(per)));
}

torch::Tensor MotionPriorKl(const DenoiserOutput& out) {
  return GaussianKl(out.mu_q, out.logvar_q, out.mu_p, out.logvar_p);
}

torch::Tensor InverseGammaKl(const torch::Tensor& a, const torch::Tensor& b, double a0, double b0) {
  return (a - a0) * torch::digamma(a) - torch::lgamma(a) + std::lgamma(a0) +
         a0 * (torch::log(b) - std::log(b0)) + a * (b0 - b) / b;
}

torch::Tensor NoisePriorKl(const InverseGammaParams& noise, const torch::Tensor& mask,
                           const DenoiserConfig& config) {
  const double a0 = 0.5 * config.noise_prior_lambda;
  const double b0 = a0 * config.noise_prior_scale_cm * config.noise_prior_scale_cm;
  const auto kl = InverseGammaKl(noise.alpha, noise.beta, a0, b0);
  return BatchMean(torch::where(mask > 0, kl, torch::zeros_like(kl)));
}

DenoiserLossTerms DenoiserLoss(const DenoiserOutput& out, const DenoiserBatch& batch,
                               const BodyModel& body, const DenoiserConfig& config,
                               double kl_weight) {
  const int64_t L = batch.y.size(1);
  auto slice_noise = [&](int64_t begin, int64_t end) {
    return InverseGammaParams{out.noise.alpha.slice(1, begin, end), out.noise.beta.slice(1, begin, end)};
  };
  DenoiserLossTerms t;
  t.kl_weight = kl_weight;
  const auto m0 = StateJointsCm(body, out.x0_sample.unsqueeze(1), batch.betas);  // [B,1,66]
  t.data_initial = DataTerm(batch.y.slice(1, 0, 1), m0, batch.mask.slice(1, 0, 1),
                            slice_noise(0, 1), config.full_elbo);
  const auto m = StateJointsCm(body, out.mu_x, batch.betas);  // [B,T,66]
  t.data_motion = DataTerm(batch.y.slice(1, 1), m, batch.mask.slice(1, 1), slice_noise(1, L),
                           config.full_elbo);
  t.motion_kl = MotionPriorKl(out);
  t.noise_kl = NoisePriorKl(out.noise, batch.mask, config);
  t.total = t.data_initial + t.data_motion + kl_weight * t.motion_kl + t.noise_kl;
  return t;
}

}  // namespace mdvae
