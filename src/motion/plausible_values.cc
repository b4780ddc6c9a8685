#include "motion/plausible_values.h"

#include <cmath>

#include "common/error.h"

namespace mdvae {

void CheckCoordinatesWithinReach(const torch::Tensor& positions, const std::string& name, const std::string& where) {
  if (!positions.defined() || positions.numel() == 0) return;
  const auto flat = positions.to(torch::kFloat64).reshape({positions.size(0), -1});
  const auto far = torch::isfinite(flat).logical_and(flat.abs() > kMaxCoordinateMetres);
  if (!far.any().item<bool>()) return;
  const auto index = far.nonzero()[0];
  const int64_t frame = index[0].item<int64_t>();
  const double value = flat[frame][index[1].item<int64_t>()].item<double>();
  throw MakeError(where, "'", name, "' has a coordinate of ", value, " m at frame ", frame,
                  ", beyond 1 km: not a body's motion (check the units)");
}

void CheckBetasPlausible(const torch::Tensor& betas, const std::string& name, const std::string& where) {
  if (!betas.defined() || betas.numel() == 0) return;
  const auto flat = betas.to(torch::kFloat64).reshape({-1});
  const auto bad = torch::logical_not(torch::isfinite(flat)).logical_or(flat.abs() > kMaxAbsBeta);
  if (!bad.any().item<bool>()) return;
  const int64_t k = bad.nonzero()[0][0].item<int64_t>();
  throw MakeError(where, "'", name, "' entry ", k, " is ", flat[k].item<double>(),
                  ": shape coefficients beyond +-10 are no body the model knows");
}

}  // namespace mdvae
