#include "denoise/internal/elbo_terms.h"

#include <gtest/gtest.h>

#include <cmath>

#include "prior/dvae_loss.h"
#include "test_support.h"

namespace mdvae {
namespace {


TEST(DataTerm, MatchesHandComputation) {
  // One window, two coordinates, one masked out.
  const auto y = torch::tensor({1.0, 5.0}, kF64).view({1, 1, 2});
  const auto m = torch::tensor({0.0, 2.0}, kF64).view({1, 1, 2});
  const auto mask = torch::tensor({1.0, 0.0}, kF64).view({1, 1, 2});
  InverseGammaParams p{torch::tensor({3.0, 2.0}, kF64).view({1, 1, 2}),
                       torch::tensor({2.0, 1.0}, kF64).view({1, 1, 2})};
  // 0.5 * (3/2 * (1-0)^2) = 0.75; full: + 0.5 * (log 2 - digamma(3)), digamma(3) = 1.5 - gamma.
  const double euler_gamma = 0.57721566490153286;
  EXPECT_NEAR(DataTerm(y, m, mask, p, false).item<double>(), 0.75, 1e-12);
  EXPECT_NEAR(DataTerm(y, m, mask, p, true).item<double>(),
              0.75 + 0.5 * (std::log(2.0) - (1.5 - euler_gamma)), 1e-12);
}

TEST(DataTerm, MaskedNonFiniteValuesHaveNoInfluence) {
  auto y = torch::tensor({1.0, 2.0}, kF64).view({1, 1, 2});
  const auto m = torch::zeros({1, 1, 2}, kF64);
  const auto mask = torch::tensor({1.0, 0.0}, kF64).view({1, 1, 2});
  InverseGammaParams p{torch::full({1, 1, 2}, 2.0, kF64), torch::full({1, 1, 2}, 1.0, kF64)};
  const double before = DataTerm(y, m, mask, p, true).item<double>();
  y[0][0][1] = std::nan("");
  EXPECT_DOUBLE_EQ(DataTerm(y, m, mask, p, true).item<double>(), before);
}

TEST(DataTerm, ExpectedLogLikelihoodMatchesMonteCarlo) {
  // -E_v[log N(y; m, v)] - 0.5 log(2 pi) over v ~ IG(a, b), by sampling v = 1/w, w ~ Gamma.
  const double a = 2.5, b = 3.0, r = 1.7;
  torch::manual_seed(0);
  const auto w = torch::_standard_gamma(torch::full({400000}, a, kF64)) / b;
  const double mc = (0.5 * (r * r * w - torch::log(w))).mean().item<double>();
  InverseGammaParams p{torch::full({1, 1, 1}, a, kF64), torch::full({1, 1, 1}, b, kF64)};
  const double closed = DataTerm(torch::full({1, 1, 1}, r, kF64), torch::zeros({1, 1, 1}, kF64),
                                 torch::ones({1, 1, 1}, kF64), p, true).item<double>();
  EXPECT_NEAR(closed, mc, 5e-3);
}

TEST(InverseGammaKl, ZeroForEqualDistributions) {
  const auto a = torch::tensor({1.5, 3.0}, kF64), b = torch::tensor({2.0, 0.5}, kF64);
  EXPECT_NEAR(InverseGammaKl(a.narrow(0, 0, 1), b.narrow(0, 0, 1), 1.5, 2.0).item<double>(), 0, 1e-12);
  EXPECT_NEAR(InverseGammaKl(a.narrow(0, 1, 1), b.narrow(0, 1, 1), 3.0, 0.5).item<double>(), 0, 1e-12);
}

double LogIgDensity(double v, double a, double b) {
  return a * std::log(b) - std::lgamma(a) - (a + 1) * std::log(v) - b / v;
}

TEST(InverseGammaKl, MatchesNumericalQuadrature) {
  // KL = int q log(q/p) dv, integrated in u = log v on a fine grid (trapezoid rule).
  for (const auto& [a, b, a0, b0] : std::vector<std::array<double, 4>>{
           {2.5, 3.0, 1.0, 1.0}, {1.2, 0.4, 2.0, 8.0}, {7.0, 20.0, 1.5, 1.5}}) {
    double kl = 0;
    const double lo = -12, hi = 14, h = 1e-4;
    for (double u = lo; u <= hi; u += h) {
      const double v = std::exp(u);
      const double lq = LogIgDensity(v, a, b), lp = LogIgDensity(v, a0, b0);
      const double wgt = (u == lo || u + h > hi) ? 0.5 : 1.0;
      kl += wgt * std::exp(lq) * (lq - lp) * v * h;
    }
    const double closed =
        InverseGammaKl(torch::full({1}, a, kF64), torch::full({1}, b, kF64), a0, b0).item<double>();
    EXPECT_NEAR(closed, kl, 1e-6 * std::max(1.0, kl)) << a << " " << b << " " << a0 << " " << b0;
  }
}

TEST(NoisePriorKl, UsesScaledPriorAndMask) {
  DenoiserConfig c;
  c.noise_prior_lambda = 4.0;
  c.noise_prior_scale_cm = 3.0;  // prior IG(2, 2 * 9)
  InverseGammaParams p{torch::full({2, 1, 2}, 2.0, kF64), torch::full({2, 1, 2}, 18.0, kF64)};
  const auto mask = torch::ones({2, 1, 2}, kF64);
  EXPECT_NEAR(NoisePriorKl(p, mask, c).item<double>(), 0.0, 1e-12);
  p.beta[0][0][0] = 5.0;
  const double one = InverseGammaKl(torch::full({1}, 2.0, kF64), torch::full({1}, 5.0, kF64), 2.0, 18.0)
                         .item<double>();
  EXPECT_NEAR(NoisePriorKl(p, mask, c).item<double>(), one / 2, 1e-12);  // batch mean
  auto masked = mask.clone();
  masked[0][0][0] = 0;
  EXPECT_NEAR(NoisePriorKl(p, masked, c).item<double>(), 0.0, 1e-12);
}

TEST(MotionPriorKl, IsThePriorModulesGaussianKl) {
  DenoiserOutput out;
  torch::manual_seed(2);
  out.mu_q = torch::randn({2, 3, 4}, kF64);
  out.logvar_q = torch::randn({2, 3, 4}, kF64);
  out.mu_p = torch::randn({2, 3, 4}, kF64);
  out.logvar_p = torch::randn({2, 3, 4}, kF64);
  EXPECT_DOUBLE_EQ(MotionPriorKl(out).item<double>(),
                   GaussianKl(out.mu_q, out.logvar_q, out.mu_p, out.logvar_p).item<double>());
  // One coordinate by hand: KL(N(1, 1) || N(0, e)) = 0.5 (1 - 0 + (1 + 1)/e - 1).
  const auto one = [](double v) { return torch::full({1, 1, 1}, v, kF64); };
  out.mu_q = one(1);
  out.logvar_q = one(0);
  out.mu_p = one(0);
  out.logvar_p = one(1);
  EXPECT_NEAR(MotionPriorKl(out).item<double>(), 0.5 * (1 + 2 / std::exp(1.0) - 1), 1e-12);
}

}  // namespace
}  // namespace mdvae
