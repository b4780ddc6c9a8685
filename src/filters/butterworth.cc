#include "filters/butterworth.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "common/error.h"
#include "filters/internal/joint_tracks.h"

namespace mdvae {
namespace {

// Transposed direct form II over `x` in place, started at the steady state of input x[0]
// (each section has DC gain 1, so its steady-state output is x[0] too).
void RunCascade(const std::vector<FilterSection>& sections, std::vector<double>* x) {
  if (x->empty()) return;
  for (const FilterSection& s : sections) {
    const double x0 = (*x)[0];
    double z1 = (s.b1 + s.b2 - s.a1 - s.a2) * x0, z2 = (s.b2 - s.a2) * x0;
    for (double& v : *x) {
      const double in = v;
      const double y = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * y + z2;
      z2 = s.b2 * in - s.a2 * y;
      v = y;
    }
  }
}

}  // namespace

void ButterworthOptions::Validate(const char* where, double fps) const {
  if (order < 1 || order > 8) throw MakeError(where, "order must be in 1..8, got ", order);
  if (!(fps > 0) || !std::isfinite(fps)) throw MakeError(where, "fps must be finite and > 0, got ", fps);
  if (!(cutoff_hz > 0) || !(cutoff_hz < fps / 2)) {
    throw MakeError(where, "cutoff_hz must be in (0, fps/2 = ", fps / 2, "), got ", cutoff_hz);
  }
}

std::vector<FilterSection> ButterworthSections(const ButterworthOptions& options, double fps) {
  options.Validate("ButterworthSections", fps);
  // Pre-warped analog cutoff (bilinear transform s = (1 - z^-1) / (1 + z^-1), unit sampling).
  const double k = std::tan(M_PI * options.cutoff_hz / fps);
  std::vector<FilterSection> sections;
  const int n = options.order;
  for (int i = 0; i < n / 2; ++i) {
    // Analog pole pair at angle theta from the negative real axis: s^2 + 2 sin(phi) s + 1,
    // phi = pi (2i + 1) / (2n); scaled by k and mapped through the bilinear transform.
    const double damping = 2.0 * std::sin(M_PI * (2 * i + 1) / (2.0 * n));
    const double norm = 1.0 / (1.0 + damping * k + k * k);
    const double b0 = k * k * norm;
    sections.push_back({b0, 2 * b0, b0, 2.0 * (k * k - 1.0) * norm, (1.0 - damping * k + k * k) * norm});
  }
  if (n % 2 == 1) {
    // The real pole s = -1: k / (s + k).
    const double b0 = k / (k + 1.0);
    sections.push_back({b0, b0, 0.0, (k - 1.0) / (k + 1.0), 0.0});
  }
  return sections;
}

double CascadeMagnitude(const std::vector<FilterSection>& sections, double frequency_hz, double fps) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * frequency_hz / fps);  // z^-1
  std::complex<double> h = 1.0;
  for (const FilterSection& s : sections) {
    h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
  }
  return std::abs(h);
}

int ButterworthPadFrames(const ButterworthOptions& options, double fps, int frames) {
  const int transient = std::max(3 * (options.order + 1), static_cast<int>(std::ceil(fps / options.cutoff_hz)));
  return std::max(0, std::min(frames - 1, transient));
}

std::vector<double> ZeroPhaseFilter(const std::vector<double>& values, const std::vector<FilterSection>& sections,
                                    int pad_frames) {
  const int n = static_cast<int>(values.size());
  if (n == 0) return {};
  const int pad = std::clamp(pad_frames, 0, n - 1);
  // The line through the end samples is taken out and added back unfiltered: the low-pass
  // passes a line in its steady state anyway, and without it the passes start from 0 at both
  // ends, so a trend leaves no start-up transient.
  const double slope = n > 1 ? (values[n - 1] - values[0]) / (n - 1) : 0.0;
  auto line = [&](int t) { return values[0] + slope * t; };
  std::vector<double> x;
  x.reserve(n + 2 * pad);
  for (int k = pad; k >= 1; --k) x.push_back(-(values[k] - line(k)));  // odd reflection about frame 0
  for (int t = 0; t < n; ++t) x.push_back(values[t] - line(t));
  for (int k = 1; k <= pad; ++k) x.push_back(-(values[n - 1 - k] - line(n - 1 - k)));
  RunCascade(sections, &x);
  std::reverse(x.begin(), x.end());
  RunCascade(sections, &x);
  std::reverse(x.begin(), x.end());
  std::vector<double> out(n);
  for (int t = 0; t < n; ++t) out[t] = x[pad + t] + line(t);
  return out;
}

std::vector<double> ButterworthSmooth(const std::vector<double>& values, double fps, const ButterworthOptions& options) {
  return ZeroPhaseFilter(values, ButterworthSections(options, fps),
                         ButterworthPadFrames(options, fps, static_cast<int>(values.size())));
}

torch::Tensor ButterworthJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                                const ButterworthOptions& options) {
  const std::vector<FilterSection> sections = ButterworthSections(options, fps);
  const torch::Tensor mask = internal::CheckedObservedMask(joints, observed, "ButterworthJoints");
  const int pad = ButterworthPadFrames(options, fps, static_cast<int>(joints.size(0)));
  return internal::FilterFilledTracks(joints, mask,
                                      [&](const std::vector<double>& v) { return ZeroPhaseFilter(v, sections, pad); });
}

}  // namespace mdvae
