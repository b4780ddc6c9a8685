#include "filters/one_euro.h"

#include <cmath>

#include "common/error.h"
#include "filters/internal/joint_tracks.h"

namespace mdvae {
namespace {

double Alpha(double cutoff_hz, double dt) {
  const double tau = 1.0 / (2.0 * M_PI * cutoff_hz);
  return 1.0 / (1.0 + tau / dt);
}

void CheckFps(double fps, const char* where) {
  if (!(fps > 0) || !std::isfinite(fps)) throw MakeError(where, "fps must be finite and > 0, got ", fps);
}

}  // namespace

void OneEuroOptions::Validate(const char* where) const {
  if (!(min_cutoff_hz > 0) || !(d_cutoff_hz > 0)) {
    throw MakeError(where, "min_cutoff_hz and d_cutoff_hz must be > 0, got ", min_cutoff_hz, " and ", d_cutoff_hz);
  }
  if (!(beta >= 0)) throw MakeError(where, "beta must be >= 0, got ", beta);
}

std::vector<double> OneEuroFilterTrack(const std::vector<double>& values, const std::vector<bool>& observed,
                                       double fps, const OneEuroOptions& options) {
  options.Validate("OneEuroFilterTrack");
  CheckFps(fps, "OneEuroFilterTrack");
  const size_t n = values.size();
  std::vector<double> out(n, NAN);
  size_t first = 0;
  while (first < n && !observed[first]) ++first;
  if (first == n) return out;
  double x_hat = values[first], dx_hat = 0.0;
  size_t last = first;
  for (size_t t = 0; t <= first; ++t) out[t] = x_hat;
  for (size_t t = first + 1; t < n; ++t) {
    if (observed[t]) {
      const double dt = static_cast<double>(t - last) / fps;
      const double dx = (values[t] - x_hat) / dt;
      dx_hat += Alpha(options.d_cutoff_hz, dt) * (dx - dx_hat);
      const double cutoff = options.min_cutoff_hz + options.beta * std::abs(dx_hat);
      x_hat += Alpha(cutoff, dt) * (values[t] - x_hat);
      last = t;
    }
    out[t] = x_hat;
  }
  return out;
}

torch::Tensor OneEuroJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                            const OneEuroOptions& options) {
  options.Validate("OneEuroJoints");
  CheckFps(fps, "OneEuroJoints");
  const torch::Tensor mask = internal::CheckedObservedMask(joints, observed, "OneEuroJoints");
  return internal::FilterTracks(joints, mask,
                                [&](const std::vector<double>& v, const std::vector<bool>& seen, std::vector<double>* out) {
                                  *out = OneEuroFilterTrack(v, seen, fps, options);
                                });
}

}  // namespace mdvae
