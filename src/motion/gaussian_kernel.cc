#include "motion/gaussian_kernel.h"

namespace mdvae {

torch::Tensor GaussianSmoothFrames(const torch::Tensor& values, double sigma_frames, double truncate) {
  const int64_t N = values.size(0);
  const auto flat = values.to(torch::kFloat64).contiguous().reshape({N, -1});  // [N, C]
  auto out = torch::empty_like(flat);
  GaussianSmoothRows(flat.data_ptr<double>(), N, flat.size(1), sigma_frames, truncate, out.data_ptr<double>());
  return out.reshape(values.sizes());
}

}  // namespace mdvae
