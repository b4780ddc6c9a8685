// Helpers shared by the prior tests: a tiny config and finite differences.
#pragma once

#include <functional>

#include <torch/torch.h>

#include "config/dvae_config.h"

namespace mdvae::prior_test {

// Small sizes for fast tests; mlp_hidden 64 = 4 channels per GroupNorm group.
inline DvaeConfig TinyConfig(int state_dim = 5) {
  DvaeConfig c;
  c.name = "test";
  c.state_dim = state_dim;
  c.latent_dim = 3;
  c.lstm_hidden = 8;
  c.mlp_hidden = 64;
  c.window = 6;
  return c;
}

// Central differences of f at x for the listed flat indices (x is modified and restored).
inline std::vector<double> FiniteDifferences(const std::function<double()>& f, torch::Tensor x,
                                             const std::vector<int64_t>& flat_indices,
                                             double h = 1e-6) {
  std::vector<double> out;
  auto flat = x.view({-1});
  torch::NoGradGuard g;
  for (const int64_t i : flat_indices) {
    const double v = flat[i].item<double>();
    flat[i] = v + h;
    const double fp = f();
    flat[i] = v - h;
    const double fm = f();
    flat[i] = v;
    out.push_back((fp - fm) / (2 * h));
  }
  return out;
}

}  // namespace mdvae::prior_test
