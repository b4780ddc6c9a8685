#include "eval/gaussian_smoother.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"

namespace mdvae {
namespace {

torch::Tensor ObservedMask(const torch::Tensor& joints, const torch::Tensor& observed) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(2) != 3) {
    throw MakeError("GaussianSmoothJoints", "joints must be [N,J,3], got ",
                    joints.defined() ? joints.sizes() : c10::IntArrayRef{});
  }
  auto finite = torch::isfinite(joints).all(-1);
  if (!observed.defined()) return finite;
  if (observed.sizes() != finite.sizes()) {
    throw MakeError("GaussianSmoothJoints", "mask must be ", finite.sizes(), ", got ", observed.sizes());
  }
  return finite.logical_and(observed.to(torch::kBool));
}

}  // namespace

torch::Tensor InterpolateMissingJoints(const torch::Tensor& joints, const torch::Tensor& observed) {
  const auto mask = ObservedMask(joints, observed).contiguous();
  auto out = joints.to(torch::kFloat64).contiguous().clone();
  const int64_t N = out.size(0), J = out.size(1);
  auto* p = out.data_ptr<double>();
  const auto* m = mask.data_ptr<bool>();
  for (int64_t j = 0; j < J; ++j) {
    int64_t prev = -1;  // last observed frame
    for (int64_t t = 0; t <= N; ++t) {
      if (t < N && !m[t * J + j]) continue;
      // Frames prev+1 .. t-1 are missing: interpolate between prev and t (or hold an end).
      for (int64_t u = prev + 1; u < t; ++u) {
        for (int64_t c = 0; c < 3; ++c) {
          const double a = prev >= 0 ? p[(prev * J + j) * 3 + c] : NAN;
          const double b = t < N ? p[(t * J + j) * 3 + c] : NAN;
          double v;
          if (prev < 0 && t >= N) v = NAN;  // never observed
          else if (prev < 0) v = b;
          else if (t >= N) v = a;
          else v = a + (b - a) * static_cast<double>(u - prev) / static_cast<double>(t - prev);
          p[(u * J + j) * 3 + c] = v;
        }
      }
      prev = t;
    }
  }
  return out;
}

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

torch::Tensor GaussianSmoothFrames(const torch::Tensor& values, double sigma_frames, double truncate) {
  const int64_t N = values.size(0);
  const auto flat = values.to(torch::kFloat64).contiguous().reshape({N, -1});  // [N, C]
  auto out = torch::empty_like(flat);
  GaussianSmoothRows(flat.data_ptr<double>(), N, flat.size(1), sigma_frames, truncate, out.data_ptr<double>());
  return out.reshape(values.sizes());
}

torch::Tensor GaussianSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                   const GaussianSmootherOptions& options) {
  if (!(options.sigma_frames > 0) || !(options.truncate > 0)) {
    throw MakeError("GaussianSmoothJoints", "sigma_frames and truncate must be > 0, got ",
                    options.sigma_frames, " and ", options.truncate);
  }
  return GaussianSmoothFrames(InterpolateMissingJoints(joints, observed), options.sigma_frames, options.truncate);
}

}  // namespace mdvae
