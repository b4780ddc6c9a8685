#include "motion/plausible_values.h"

namespace mdvae {

void CheckCoordinatesWithinReach(const torch::Tensor& positions, const std::string& name, const std::string& where,
                                 int64_t first_frame) {
  if (!positions.defined() || positions.numel() == 0) return;
  const auto flat = positions.to(torch::kFloat64).reshape({positions.size(0), -1}).contiguous();
  CheckCoordinatesWithinReach(flat.data_ptr<double>(), flat.size(0), flat.size(1), name, where, first_frame);
}

void CheckBetasPlausible(const torch::Tensor& betas, const std::string& name, const std::string& where) {
  if (!betas.defined() || betas.numel() == 0) return;
  const auto flat = betas.to(torch::kFloat64).reshape({-1}).contiguous();
  CheckBetasPlausible(flat.data_ptr<double>(), flat.numel(), name, where);
}

}  // namespace mdvae
