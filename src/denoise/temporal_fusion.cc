#include "denoise/temporal_fusion.h"

#include <cmath>
#include <vector>

#include "common/error.h"

namespace mdvae {
namespace {

constexpr const char* kWhere = "TemporalFusion";

// Unnormalised Gaussian taps exp(-k^2 / 2 sigma^2), k = -radius..radius; {1} for sigma 0.
std::vector<double> GaussianTaps(double sigma, double truncate) {
  if (sigma == 0.0) return {1.0};
  const auto radius = static_cast<int64_t>(std::ceil(truncate * sigma));
  std::vector<double> taps(2 * radius + 1);
  for (int64_t k = -radius; k <= radius; ++k) {
    taps[k + radius] = std::exp(-0.5 * static_cast<double>(k * k) / (sigma * sigma));
  }
  return taps;
}

// Gaussian smoothing along the frames of an [N,C] row-major array, renormalised at the ends.
std::vector<double> SmoothFrames(const double* in, int64_t n, int64_t c, const std::vector<double>& taps) {
  const auto radius = static_cast<int64_t>(taps.size() / 2);
  std::vector<double> out(static_cast<size_t>(n * c));
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    double norm = 0;
    for (int64_t u = lo; u <= hi; ++u) norm += taps[u - t + radius];
    for (int64_t k = 0; k < c; ++k) {
      double s = 0;
      for (int64_t u = lo; u <= hi; ++u) s += taps[u - t + radius] * in[u * c + k];
      out[t * c + k] = s / norm;
    }
  }
  return out;
}

void CheckOptions(const TemporalFusionOptions& o) {
  const auto ok = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!ok(o.observation_sigma_frames) || !ok(o.decoder_sigma_frames)) {
    throw MakeError(kWhere, "kernel widths must be finite and >= 0, got ", o.observation_sigma_frames, " and ",
                    o.decoder_sigma_frames);
  }
  if (!(o.decoder_variance > 0) || !std::isfinite(o.decoder_variance) || !(o.truncate > 0)) {
    throw MakeError(kWhere, "decoder_variance and truncate must be finite and > 0, got ", o.decoder_variance,
                    " and ", o.truncate);
  }
}

}  // namespace

torch::Tensor TemporalFusion(const torch::Tensor& decoded, const torch::Tensor& observed, const torch::Tensor& mask,
                             const torch::Tensor& noise_variance, const TemporalFusionOptions& options) {
  CheckOptions(options);
  if (!decoded.defined() || decoded.dim() != 3 || decoded.size(2) != 3) {
    throw MakeError(kWhere, "decoded must be [N,J,3], got ", decoded.defined() ? decoded.sizes() : c10::IntArrayRef{});
  }
  const int64_t n = decoded.size(0), joints = decoded.size(1);
  if (!observed.defined() || observed.sizes() != decoded.sizes()) {
    throw MakeError(kWhere, "observed must be ", decoded.sizes(), ", got ",
                    observed.defined() ? observed.sizes() : c10::IntArrayRef{});
  }
  for (const auto* t : {&mask, &noise_variance}) {
    if (!t->defined() || t->dim() != 2 || t->size(0) != n || t->size(1) != joints) {
      throw MakeError(kWhere, "mask and noise_variance must be [", n, ",", joints, "], got ",
                      t->defined() ? t->sizes() : c10::IntArrayRef{});
    }
  }
  const auto d = decoded.to(torch::kFloat64).contiguous();
  const auto y = observed.to(torch::kFloat64).contiguous();
  const auto m = mask.to(torch::kFloat64).contiguous();
  const auto v = noise_variance.to(torch::kFloat64).contiguous();
  const int64_t c = joints * 3;
  const double* pd = d.data_ptr<double>();
  const std::vector<double> base =
      options.decoder_sigma_frames > 0 ? SmoothFrames(pd, n, c, GaussianTaps(options.decoder_sigma_frames, options.truncate))
                                       : std::vector<double>(pd, pd + n * c);
  // Precision-weighted residuals, per joint weight 1 / v (0 where unobserved).
  std::vector<double> weight(static_cast<size_t>(n * joints)), residual(static_cast<size_t>(n * c));
  const double* py = y.data_ptr<double>();
  const double* pm = m.data_ptr<double>();
  const double* pv = v.data_ptr<double>();
  for (int64_t i = 0; i < n * joints; ++i) {
    const bool finite = std::isfinite(py[3 * i]) && std::isfinite(py[3 * i + 1]) && std::isfinite(py[3 * i + 2]);
    const bool used = pm[i] != 0 && finite && std::isfinite(pv[i]) && pv[i] > 0;
    weight[i] = used ? 1.0 / pv[i] : 0.0;
    for (int64_t k = 0; k < 3; ++k) residual[3 * i + k] = used ? weight[i] * (py[3 * i + k] - base[3 * i + k]) : 0.0;
  }
  const std::vector<double> taps = GaussianTaps(options.observation_sigma_frames, options.truncate);
  const auto radius = static_cast<int64_t>(taps.size() / 2);
  const double prior_precision = 1.0 / options.decoder_variance;
  auto out = torch::empty({n, joints, 3}, torch::kFloat64);
  double* po = out.data_ptr<double>();
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    for (int64_t j = 0; j < joints; ++j) {
      double precision = prior_precision, sum[3] = {0, 0, 0};
      for (int64_t u = lo; u <= hi; ++u) {
        const double k = taps[u - t + radius];
        precision += k * weight[u * joints + j];
        for (int64_t a = 0; a < 3; ++a) sum[a] += k * residual[(u * joints + j) * 3 + a];
      }
      for (int64_t a = 0; a < 3; ++a) {
        const int64_t i = (t * joints + j) * 3 + a;
        po[i] = base[i] + sum[a] / precision;
      }
    }
  }
  return out;
}

}  // namespace mdvae
