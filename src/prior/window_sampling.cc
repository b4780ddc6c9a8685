#include "prior/window_sampling.h"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>
#include <map>

#include "common/error.h"

namespace mdvae {

void CheckSourceBalance(double balance) {
  if (!(balance >= 0.0 && balance <= 1.0)) {
    throw MakeError("--train_source_balance", "must be in [0, 1], got ", balance);
  }
}

std::vector<double> SourceBalanceWeights(const std::vector<std::string>& window_folders, double balance) {
  CheckSourceBalance(balance);
  std::map<std::string, int64_t> count;
  for (const std::string& f : window_folders) ++count[f];
  std::vector<double> w(window_folders.size());
  double sum = 0.0;
  for (size_t i = 0; i < w.size(); ++i) {
    w[i] = std::pow(static_cast<double>(count[window_folders[i]]), -balance);
    sum += w[i];
  }
  for (double& x : w) x *= static_cast<double>(w.size()) / sum;
  return w;
}

torch::Tensor EpochWindowOrder(int64_t num_windows, const std::vector<double>& weights, int64_t seed,
                               int64_t epoch) {
  auto rng = at::make_generator<at::CPUGeneratorImpl>(static_cast<uint64_t>(seed + epoch));
  if (weights.empty()) return torch::randperm(num_windows, rng, torch::kInt64);
  if (static_cast<int64_t>(weights.size()) != num_windows) {
    throw MakeError("window weights", weights.size(), " weights for ", num_windows, " windows");
  }
  double sum = 0.0;
  for (const double x : weights) {
    if (!(x >= 0.0 && std::isfinite(x))) throw MakeError("window weights", "a weight is ", x);
    sum += x;
  }
  if (!(sum > 0.0)) throw Error("window weights", "all weights are 0");
  return torch::multinomial(torch::tensor(weights, torch::kFloat64), num_windows, /*replacement=*/true, rng);
}

}  // namespace mdvae
