#include "kernels/temporal_fusion.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "common/error.h"
#include "kernels/gap_fill.h"
#include "kernels/gaussian_kernel.h"

namespace mdvae {
namespace {

constexpr const char* kWhere = "TemporalFusion";

// The clip's residuals against the base, with the weight of each entry.
struct Residuals {
  std::vector<double> residual;  // [N*J*3] weight * (y - base), 0 where the weight is 0
  std::vector<double> weight;    // [N*J] precision 1/v; bridged entries the joint's mean precision
  std::vector<bool> used;        // [N*J] observed with a usable variance
  std::vector<double> power;     // [N*J] |y - base|^2 / 3 where used, else 0
};

Residuals MakeResiduals(const double* py, const double* pm, const double* pv, int64_t n, int64_t joints,
                        const std::vector<double>& base, bool bridge) {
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
  // FillGapsLinear in place of pe (its unused entries are NaN, so "finite" adds nothing).
  std::unique_ptr<bool[]> used(new bool[static_cast<size_t>(n * joints)]);
  for (int64_t i = 0; i < n * joints; ++i) used[i] = r.used[i];
  FillGapsLinear(pe.data(), used.get(), n, joints);
  const double* pf = pe.data();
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

// base <- base + a (sharp - base) per joint and frame, a = s^2 / (s^2 + s_h^2) with s the speed
// of the joint in `base` (central differences, one-sided at the clip's ends); `sharp` is the
// decoded motion raw or lightly smoothed (decoder_sharp_sigma_frames).
void KeepFastDecodedMotion(const double* sharp, int64_t n, int64_t joints, double sharp_speed, double* base) {
  if (n < 2) return;
  const int64_t c = joints * 3;
  std::vector<double> blend(static_cast<size_t>(n * joints));
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - 1), hi = std::min<int64_t>(n - 1, t + 1);
    for (int64_t j = 0; j < joints; ++j) {
      double s2 = 0.0;
      for (int64_t k = 0; k < 3; ++k) {
        const double v = (base[hi * c + 3 * j + k] - base[lo * c + 3 * j + k]) / static_cast<double>(hi - lo);
        s2 += v * v;
      }
      blend[t * joints + j] = s2 / (s2 + sharp_speed * sharp_speed);
    }
  }
  for (int64_t i = 0; i < n * c; ++i) base[i] += blend[i / 3] * (sharp[i] - base[i]);
}

}  // namespace

void CheckTemporalFusionOptions(const TemporalFusionOptions& o) {
  const auto ok = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!ok(o.observation_sigma_frames) || !ok(o.decoder_sigma_frames)) {
    throw MakeError(kWhere, "kernel widths must be finite and >= 0, got ", o.observation_sigma_frames, " and ",
                    o.decoder_sigma_frames);
  }
  if (!ok(o.decoder_sharp_speed) || !ok(o.decoder_sharp_sigma_frames)) {
    throw MakeError(kWhere, "decoder_sharp_speed and decoder_sharp_sigma_frames must be finite and >= 0, got ",
                    o.decoder_sharp_speed, " and ", o.decoder_sharp_sigma_frames);
  }
  if (!(o.decoder_variance > 0) || !std::isfinite(o.decoder_variance) || !(o.truncate > 0)) {
    throw MakeError(kWhere, "decoder_variance and truncate must be finite and > 0, got ", o.decoder_variance,
                    " and ", o.truncate);
  }
}


void TemporalFusionFrames(const double* decoded, const double* observed, const double* mask,
                          const double* noise_variance, int64_t n, int64_t joints,
                          const TemporalFusionOptions& options, double* po) {
  CheckTemporalFusionOptions(options);
  const int64_t c = joints * 3;
  std::vector<double> base(decoded, decoded + n * c);
  if (options.decoder_sigma_frames > 0) {
    GaussianSmoothRows(decoded, n, c, options.decoder_sigma_frames, options.truncate, base.data());
    if (options.decoder_sharp_speed > 0) {
      std::vector<double> light;
      if (options.decoder_sharp_sigma_frames > 0) {
        light.resize(static_cast<size_t>(n * c));
        GaussianSmoothRows(decoded, n, c, options.decoder_sharp_sigma_frames, options.truncate, light.data());
      }
      KeepFastDecodedMotion(light.empty() ? decoded : light.data(), n, joints, options.decoder_sharp_speed,
                            base.data());
    }
  }
  const Residuals r = MakeResiduals(observed, mask, noise_variance, n, joints, base, options.bridge_gaps);
  const double adapt_sigma = 2.0 * options.observation_sigma_frames;
  const std::vector<double> prior_variance =
      options.adapt_decoder_variance && adapt_sigma > 0
          ? LocalDecoderVariance(r, noise_variance, n, joints, adapt_sigma, options)
          : std::vector<double>(static_cast<size_t>(n * joints), options.decoder_variance);
  const std::vector<double> taps = GaussianTaps(options.observation_sigma_frames, options.truncate);
  const auto radius = static_cast<int64_t>(taps.size() / 2);
  // Per joint the weighted moments S0 (with the prior's precision), S1, S2 of the offset d = u - t;
  // per coordinate T0 = sum k w e and T1 = sum k w d e (the residuals are stored weighted).
  std::vector<double> s0(static_cast<size_t>(joints)), s1(s0.size()), s2(s0.size());
  std::vector<double> t0(static_cast<size_t>(c)), t1(t0.size());
  for (int64_t t = 0; t < n; ++t) {
    const int64_t lo = std::max<int64_t>(0, t - radius), hi = std::min<int64_t>(n - 1, t + radius);
    for (int64_t j = 0; j < joints; ++j) s0[j] = 1.0 / prior_variance[t * joints + j];
    std::fill(t0.begin(), t0.end(), 0.0);
    if (options.local_linear) {  // the slope's moments, read only then
      std::fill(s1.begin(), s1.end(), 0.0);
      std::fill(s2.begin(), s2.end(), 0.0);
      std::fill(t1.begin(), t1.end(), 0.0);
    }
    for (int64_t u = lo; u <= hi; ++u) {
      const double k = taps[u - t + radius], d = static_cast<double>(u - t);
      const double* w = r.weight.data() + u * joints;
      const double* e = r.residual.data() + u * c;
      for (int64_t j = 0; j < joints; ++j) s0[j] += k * w[j];
      for (int64_t i = 0; i < c; ++i) t0[i] += k * e[i];
      if (!options.local_linear) continue;
      for (int64_t j = 0; j < joints; ++j) s1[j] += k * w[j] * d, s2[j] += k * w[j] * d * d;
      for (int64_t i = 0; i < c; ++i) t1[i] += k * d * e[i];
    }
    for (int64_t i = 0; i < c; ++i) {
      const int64_t j = i / 3;
      // The weighted least-squares line's intercept, (T0 S2 - T1 S1) / (S0 S2 - S1^2); the
      // constant fit T0 / S0 where no slope can be told (one frame, or the constant option).
      const double det = s0[j] * s2[j] - s1[j] * s1[j];
      const double a = options.local_linear && det > 1e-12 * s0[j] * s2[j]
                           ? (t0[i] * s2[j] - t1[i] * s1[j]) / det
                           : t0[i] / s0[j];
      po[t * c + i] = base[t * c + i] + a;
    }
  }
}

}  // namespace mdvae
