#include "filters/kalman_smoother.h"

#include <Eigen/Dense>

#include <cmath>

#include "common/error.h"
#include "filters/internal/joint_tracks.h"

namespace mdvae {
namespace {

bool PositiveFinite(double v) { return v > 0 && std::isfinite(v); }

}  // namespace

void KalmanSmootherOptions::Validate(const char* where) const {
  if (!PositiveFinite(process_noise) || !PositiveFinite(measurement_noise) || !PositiveFinite(initial_position_var) ||
      !PositiveFinite(initial_velocity_var)) {
    throw MakeError(where, "noises and initial variances must be finite and > 0, got q ", process_noise, ", r ",
                    measurement_noise, ", P0 ", initial_position_var, ", ", initial_velocity_var);
  }
}

std::vector<double> KalmanSmoothTrack(const std::vector<double>& values, const std::vector<bool>& observed,
                                      double fps, const KalmanSmootherOptions& options) {
  options.Validate("KalmanSmoothTrack");
  if (!PositiveFinite(fps)) throw MakeError("KalmanSmoothTrack", "fps must be finite and > 0, got ", fps);
  const size_t n = values.size();
  size_t first = 0;
  while (first < n && !observed[first]) ++first;
  if (first == n) return std::vector<double>(n, NAN);

  using Vec = Eigen::Vector2d;
  using Mat = Eigen::Matrix2d;
  const double dt = 1.0 / fps, q = options.process_noise, r = options.measurement_noise;
  Mat f;
  f << 1, dt, 0, 1;
  Mat qm;
  qm << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
  // Forward pass: predicted (x_pred, p_pred) and filtered (x_filt, p_filt) moments per frame.
  std::vector<Vec> x_pred(n), x_filt(n);
  std::vector<Mat> p_pred(n), p_filt(n);
  x_pred[0] = Vec(values[first], 0.0);
  p_pred[0] = Vec(options.initial_position_var, options.initial_velocity_var).asDiagonal();
  for (size_t t = 0; t < n; ++t) {
    if (t > 0) {
      x_pred[t] = f * x_filt[t - 1];
      p_pred[t] = f * p_filt[t - 1] * f.transpose() + qm;
    }
    x_filt[t] = x_pred[t];
    p_filt[t] = p_pred[t];
    if (observed[t]) {
      // H = [1 0]: the innovation's variance is P(0,0) + r, the gain P's first column over it.
      const double s = p_pred[t](0, 0) + r;
      const Vec k = p_pred[t].col(0) / s;
      x_filt[t] = x_pred[t] + k * (values[t] - x_pred[t](0));
      p_filt[t] = p_pred[t] - k * p_pred[t].row(0);
    }
  }
  // RTS backward pass: x_s(t) = x_f(t) + C (x_s(t+1) - x_pred(t+1)), C = P_f F' P_pred(t+1)^-1.
  std::vector<double> out(n);
  Vec x_smooth = x_filt[n - 1];
  out[n - 1] = x_smooth(0);
  for (size_t t = n - 1; t-- > 0;) {
    const Mat c = p_filt[t] * f.transpose() * p_pred[t + 1].inverse();
    x_smooth = x_filt[t] + c * (x_smooth - x_pred[t + 1]);
    out[t] = x_smooth(0);
  }
  return out;
}

torch::Tensor KalmanSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                                 const KalmanSmootherOptions& options) {
  options.Validate("KalmanSmoothJoints");
  if (!PositiveFinite(fps)) throw MakeError("KalmanSmoothJoints", "fps must be finite and > 0, got ", fps);
  const torch::Tensor mask = internal::CheckedObservedMask(joints, observed, "KalmanSmoothJoints");
  return internal::FilterTracks(joints, mask,
                                [&](const std::vector<double>& v, const std::vector<bool>& seen, std::vector<double>* out) {
                                  *out = KalmanSmoothTrack(v, seen, fps, options);
                                });
}

}  // namespace mdvae
