// A constant-velocity Kalman filter with a Rauch-Tung-Striebel (RTS) smoother, per joint
// coordinate. State s_t = (p_t, v_t), frames dt = 1/fps apart:
//   s_{t+1} = F s_t + w_t,  F = [1 dt; 0 1],  w_t ~ N(0, Q),  Q = q [dt^3/3 dt^2/2; dt^2/2 dt]
//   (white-noise acceleration of spectral density q, m^2/s^3)
//   z_t = p_t + e_t,  e_t ~ N(0, r)   (only where the frame is observed: a missing entry is a
//   prediction without an update)
//   s_0 ~ N((z_first, 0), diag(initial_position_var, initial_velocity_var)), z_first the
//   first observed value.
// The RTS pass returns the posterior means E[p_t | all observations], i.e. the minimiser of
//   (s_0 - m_0)' P_0^-1 (s_0 - m_0) + sum_t w_t' Q^-1 w_t + sum_{t observed} (z_t - p_t)^2 / r,
// which is what the tests check it against. Only q / r shapes the result (and the prior).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace mdvae {

struct KalmanSmootherOptions {
  double process_noise = 1.0;          // q, m^2/s^3 (higher: follows the data more)
  double measurement_noise = 1e-3;     // r, m^2 (the observation's variance)
  double initial_position_var = 1.0;   // m^2, prior on the first frame's position
  double initial_velocity_var = 10.0;  // m^2/s^2, prior on the first frame's velocity

  // Throws mdvae::Error("<where>: ...") for a variance or noise that is not finite and > 0.
  void Validate(const char* where) const;
};

// One trajectory at `fps`; observed[t] false: values[t] is not read. Every frame gets an
// estimate once one is observed (all NaN when none is).
std::vector<double> KalmanSmoothTrack(const std::vector<double>& values, const std::vector<bool>& observed,
                                      double fps, const KalmanSmootherOptions& options);

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry). Returns [N,J,3] float64
// (a joint never observed stays NaN). Throws for bad shapes, options or fps <= 0.
torch::Tensor KalmanSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                                 const KalmanSmootherOptions& options = {});

}  // namespace mdvae
