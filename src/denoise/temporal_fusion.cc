#include "denoise/temporal_fusion.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "motion/gap_fill.h"
#include "motion/gaussian_kernel.h"

namespace mdvae {
namespace {

constexpr const char* kWhere = "TemporalFusion";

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

void CheckShapes(const torch::Tensor& decoded, const torch::Tensor& observed, const torch::Tensor& mask,
                 const torch::Tensor& noise_variance) {
  if (!decoded.defined() || decoded.dim() != 3 || decoded.size(2) != 3) {
    throw MakeError(kWhere, "decoded must be [N,J,3], got ", decoded.defined() ? decoded.sizes() : c10::IntArrayRef{});
  }
  if (!observed.defined() || observed.sizes() != decoded.sizes()) {
    throw MakeError(kWhere, "observed must be ", decoded.sizes(), ", got ",
                    observed.defined() ? observed.sizes() : c10::IntArrayRef{});
  }
  for (const auto* t : {&mask, &noise_variance}) {
    if (!t->defined() || t->dim() != 2 || t->size(0) != decoded.size(0) || t->size(1) != decoded.size(1)) {
      throw MakeError(kWhere, "mask and noise_variance must be [", decoded.size(0), ",", decoded.size(1), "], got ",
                      t->defined() ? t->sizes() : c10::IntArrayRef{});
    }
  }
}

// The clip's residuals against the base, with the weight of each entry.
struct Residuals {
  std::vector<double> residual;  // [N*J*3] weight * (y - base), 0 where the weight is 0
  std::vector<double> weight;    // [N*J] precision 1/v; bridged entries the joint's mean precision
  std::vector<bool> used;        // [N*J] observed with a usable variance
  std::vector<double> power;     // [N*J] |y - base|^2 / 3 where used, else 0
};

Residuals MakeResiduals(const torch::Tensor& y, const torch::Tensor& m, const torch::Tensor& v,
                        const std::vector<double>& base, bool bridge) {
  const int64_t n = y.size(0), joints = y.size(1);
  const double* py = y.data_ptr<double>();
  const double* pm = m.data_ptr<double>();
  const double* pv = v.data_ptr<double>();
  Residuals r;
  r.residual.assign(static_cast<size_t>(n * joints * 3), 0.0);
  r.weight.assign(static_cast<size_t>(n * joints), 0.0);
  r.used.assign(static_cast<size_t>(n * joints), false);
  r.power.assign(static_cast<size_t>(n * joints), 0.0);
  std::vector<double> pe(static_cast<size_t>(n * joints * 3), NAN);
  for (int64_t i = 0; i < n * joints; ++i) {
    const bool finite = std::isfinite(py[3 * i]) && std::isfinite(py[3 * i + 1]) && std::isfinite(py[3 * i + 2]);
    r.used[i] = pm[i] != 0 && finite && std::isfinite(pv[i]) && pv[i] > 0;
    if (!r.used[i]) continue;
    r.weight[i] = 1.0 / pv[i];
    for (int64_t k = 0; k < 3; ++k) {
      pe[3 * i + k] = py[3 * i + k] - base[3 * i + k];
      r.residual[3 * i + k] = r.weight[i] * pe[3 * i + k];
      r.power[i] += pe[3 * i + k] * pe[3 * i + k] / 3.0;
    }
  }
  if (!bridge) return r;
  // Gaps: the residual interpolated linearly between the nearest observed frames (held at the
  // clip's ends), weighted like the joint's observed entries on average. Only joints with a
  // gap need the fill (a fully observed clip has none).
  std::vector<double> sums(static_cast<size_t>(joints), 0.0);
  std::vector<int64_t> counts(static_cast<size_t>(joints), 0);
  bool any_gap = false;
  for (int64_t j = 0; j < joints; ++j) {
    for (int64_t t = 0; t < n; ++t) {
      if (r.used[t * joints + j]) sums[j] += r.weight[t * joints + j], ++counts[j];
    }
    any_gap = any_gap || (counts[j] > 0 && counts[j] < n);
  }
  if (!any_gap) return r;
  auto used = torch::zeros({n, joints}, torch::kBool);
  for (int64_t i = 0; i < n * joints; ++i) used.data_ptr<bool>()[i] = r.used[i];
  const auto e = torch::from_blob(pe.data(), {n, joints, 3}, torch::kFloat64);
  const auto filled = InterpolateMissingJoints(e, used).contiguous();
  const double* pf = filled.data_ptr<double>();
  for (int64_t j = 0; j < joints; ++j) {
    const double sum = sums[j];
    const int64_t count = counts[j];
    if (count == 0 || count == n) continue;  // never observed: nothing to bridge from
    for (int64_t t = 0; t < n; ++t) {
      const int64_t i = t * joints + j;
      if (r.used[i]) continue;
      r.weight[i] = sum / static_cast<double>(count);
      for (int64_t k = 0; k < 3; ++k) r.residual[3 * i + k] = r.weight[i] * pf[3 * i + k];
    }
  }
  return r;
}

// Per entry: the prior variance of the correction, max(sigma_x^2, local mean |e|^2 / 3 minus the
// local mean noise variance) over a kernel of `sigma` frames on the observed entries.
std::vector<double> LocalDecoderVariance(const Residuals& r, const double* pv, int64_t n, int64_t joints,
                                         double sigma, const TemporalFusionOptions& o) {
  // Per observed entry 1 and v (0 elsewhere), so the kernel sums are plain dot products.
  std::vector<double> used(static_cast<size_t>(n * joints), 0.0), noise(used.size(), 0.0);
  for (int64_t i = 0; i < n * joints; ++i) {
    if (r.used[i]) used[i] = 1.0, noise[i] = pv[i];
  }
  const std::vector<double>& power = r.power;
  std::vector<double> out(static_cast<size_t>(n * joints), o.decoder_variance);
  const std::vector<double> taps = GaussianTaps(sigma, o.truncate);
  const auto radius = static_cast<int64_t>(taps.size() / 2);
  std::vector<double> mass(static_cast<size_t>(joints)), p(mass.size()), v(mass.size());
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    std::fill(mass.begin(), mass.end(), 0.0);
    std::fill(p.begin(), p.end(), 0.0);
    std::fill(v.begin(), v.end(), 0.0);
    for (int64_t u = lo; u <= hi; ++u) {
      const double k = taps[u - t + radius];
      for (int64_t j = 0; j < joints; ++j) {
        const int64_t i = u * joints + j;
        mass[j] += k * used[i];
        p[j] += k * power[i];
        v[j] += k * noise[i];
      }
    }
    for (int64_t j = 0; j < joints; ++j) {
      if (mass[j] > 0) out[t * joints + j] = std::max(o.decoder_variance, (p[j] - v[j]) / mass[j]);
    }
  }
  return out;
}

}  // namespace

torch::Tensor TemporalFusion(const torch::Tensor& decoded, const torch::Tensor& observed, const torch::Tensor& mask,
                             const torch::Tensor& noise_variance, const TemporalFusionOptions& options) {
  CheckOptions(options);
  CheckShapes(decoded, observed, mask, noise_variance);
  const int64_t n = decoded.size(0), joints = decoded.size(1), c = joints * 3;
  const auto d = decoded.to(torch::kFloat64).contiguous();
  const auto y = observed.to(torch::kFloat64).contiguous();
  const auto m = mask.to(torch::kFloat64).contiguous();
  const auto v = noise_variance.to(torch::kFloat64).contiguous();
  const auto smoothed = options.decoder_sigma_frames > 0
                            ? GaussianSmoothFrames(d, options.decoder_sigma_frames, options.truncate).contiguous()
                            : d;
  const double* pd = smoothed.data_ptr<double>();
  const std::vector<double> base(pd, pd + n * c);
  const Residuals r = MakeResiduals(y, m, v, base, options.bridge_gaps);
  const double adapt_sigma = 2.0 * options.observation_sigma_frames;
  const std::vector<double> prior_variance =
      options.adapt_decoder_variance && adapt_sigma > 0
          ? LocalDecoderVariance(r, v.data_ptr<double>(), n, joints, adapt_sigma, options)
          : std::vector<double>(static_cast<size_t>(n * joints), options.decoder_variance);
  const std::vector<double> taps = GaussianTaps(options.observation_sigma_frames, options.truncate);
  const auto radius = static_cast<int64_t>(taps.size() / 2);
  auto out = torch::empty({n, joints, 3}, torch::kFloat64);
  double* po = out.data_ptr<double>();
  std::vector<double> precision(static_cast<size_t>(joints)), sum(static_cast<size_t>(c));
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    for (int64_t j = 0; j < joints; ++j) precision[j] = 1.0 / prior_variance[t * joints + j];
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int64_t u = lo; u <= hi; ++u) {
      const double k = taps[u - t + radius];
      const double* w = r.weight.data() + u * joints;
      const double* e = r.residual.data() + u * c;
      for (int64_t j = 0; j < joints; ++j) precision[j] += k * w[j];
      for (int64_t i = 0; i < c; ++i) sum[i] += k * e[i];
    }
    for (int64_t i = 0; i < c; ++i) po[t * c + i] = base[t * c + i] + sum[i] / precision[i / 3];
  }
  return out;
}

}  // namespace mdvae
