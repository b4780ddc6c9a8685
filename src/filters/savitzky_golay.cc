#include "filters/savitzky_golay.h"

#include <Eigen/Dense>

#include <algorithm>

#include "common/error.h"
#include "filters/internal/joint_tracks.h"

namespace mdvae {

void SavitzkyGolayOptions::Validate(const char* where) const {
  if (window < 1 || window % 2 == 0) throw MakeError(where, "window must be odd and >= 1, got ", window);
  if (order < 0 || order >= window) throw MakeError(where, "order must be in [0, window), got ", order);
}

std::vector<std::vector<double>> SavitzkyGolayWeights(int window, int order) {
  // Vandermonde matrix of the window's frames, centred and scaled to [-1, 1] so that high
  // orders stay well conditioned; the fit's hat matrix is A (A^T A)^-1 A^T = A pinv(A).
  const double half = std::max(1, window / 2);
  Eigen::MatrixXd a(window, order + 1);
  for (int i = 0; i < window; ++i) {
    const double u = (i - window / 2) / half;
    double p = 1.0;
    for (int k = 0; k <= order; ++k, p *= u) a(i, k) = p;
  }
  const Eigen::MatrixXd pinv = a.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd hat = a * pinv;
  std::vector<std::vector<double>> rows(window, std::vector<double>(window));
  for (int r = 0; r < window; ++r) {
    for (int i = 0; i < window; ++i) rows[r][i] = hat(r, i);
  }
  return rows;
}

std::vector<double> SavitzkyGolaySmooth(const std::vector<double>& values, const SavitzkyGolayOptions& options) {
  options.Validate("SavitzkyGolaySmooth");
  const int n = static_cast<int>(values.size());
  std::vector<double> out(n);
  if (n == 0) return out;
  if (n < options.window) {
    // One polynomial through the whole clip (its hat matrix has every row needed).
    const auto h = SavitzkyGolayWeights(n, std::min(options.order, n - 1));
    for (int t = 0; t < n; ++t) {
      double s = 0;
      for (int i = 0; i < n; ++i) s += h[t][i] * values[i];
      out[t] = s;
    }
    return out;
  }
  const int w = options.window, m = w / 2;
  const auto h = SavitzkyGolayWeights(w, options.order);
  for (int t = 0; t < n; ++t) {
    // The window used: centred inside, the first / last `w` frames near the ends.
    const int start = std::clamp(t - m, 0, n - w);
    const std::vector<double>& row = h[t - start];
    double s = 0;
    for (int i = 0; i < w; ++i) s += row[i] * values[start + i];
    out[t] = s;
  }
  return out;
}

torch::Tensor SavitzkyGolayJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                  const SavitzkyGolayOptions& options) {
  options.Validate("SavitzkyGolayJoints");
  const torch::Tensor mask = internal::CheckedObservedMask(joints, observed, "SavitzkyGolayJoints");
  return internal::FilterFilledTracks(joints, mask,
                                      [&](const std::vector<double>& v) { return SavitzkyGolaySmooth(v, options); });
}

}  // namespace mdvae
