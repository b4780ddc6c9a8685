#include "kernels/gaussian_kernel.h"

#include <algorithm>
#include <cmath>

namespace mdvae {

std::vector<double> GaussianTaps(double sigma_frames, double truncate) {
  if (sigma_frames == 0.0) return {1.0};
  const auto radius = static_cast<int64_t>(std::ceil(truncate * sigma_frames));
  std::vector<double> taps(2 * radius + 1);
  for (int64_t k = -radius; k <= radius; ++k) {
    taps[k + radius] = std::exp(-0.5 * static_cast<double>(k * k) / (sigma_frames * sigma_frames));
  }
  return taps;
}

void GaussianSmoothRows(const double* in, int64_t n, int64_t columns, double sigma_frames, double truncate,
                        double* out) {
  const std::vector<double> w = GaussianTaps(sigma_frames, truncate);
  const auto radius = static_cast<int64_t>(w.size() / 2);
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    double norm = 0;
    for (int64_t u = lo; u <= hi; ++u) norm += w[u - t + radius];
    for (int64_t c = 0; c < columns; ++c) {
      double s = 0;
      for (int64_t u = lo; u <= hi; ++u) s += w[u - t + radius] * in[u * columns + c];
      out[t * columns + c] = s / norm;
    }
  }
}

}  // namespace mdvae
