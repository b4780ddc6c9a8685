// The classical baselines a study compares the denoiser with, their parameter grids (tuned on
// the validation split by study/baseline_tuning.h) and one call that runs any of them on a clip.
// Every baseline reads joints [N,22,3] with the observation's mask and returns [N,22,3] metres:
//   gaussian     eval/gaussian_smoother.h      sigma_frames
//   savgol       filters/savitzky_golay.h      window, order
//   one-euro     filters/one_euro.h            min_cutoff_hz, beta (d_cutoff_hz fixed at 1 Hz)
//   butterworth  filters/butterworth.h         order, cutoff_hz (zero phase)
//   kalman       filters/kalman_smoother.h     process_noise q (measurement noise r fixed: only
//                                              q / r shapes the smoothed mean)
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "eval/gaussian_smoother.h"
#include "filters/butterworth.h"
#include "filters/kalman_smoother.h"
#include "filters/one_euro.h"
#include "filters/savitzky_golay.h"
#include "study/study_method.h"

namespace mdvae {

// One baseline with one setting of its parameters (only the field of `kind` is read).
struct BaselineParams {
  BaselineKind kind = BaselineKind::kGaussian;
  GaussianSmootherOptions gaussian;
  SavitzkyGolayOptions savgol;
  OneEuroOptions one_euro;
  ButterworthOptions butterworth;
  KalmanSmootherOptions kalman;
};

// "sigma_frames=2", "window=9 order=2", "min_cutoff_hz=1 beta=0.5", "order=2 cutoff_hz=4",
// "q=10 r=0.0016": what the CSV, the summary and the tuning table print.
std::string BaselineParamString(const BaselineParams& params);

// The grid tuned over, in a fixed order (ties go to the first):
//   gaussian     sigma_frames 1 1.5 2 3 4 6 8
//   savgol       window 5 9 13 17 25 33 45 x order 2 4
//   one-euro     min_cutoff_hz 0.25 0.5 1 2 4 8 x beta 0 0.5 2 8 32
//   butterworth  order 2 4 x cutoff_hz 1 1.5 2 3 4 6 8 (those below fps / 2)
//   kalman       q 0.1 0.3 1 3 10 30 100 300 m^2/s^3 at r = 0.0016 m^2
std::vector<BaselineParams> BaselineGrid(BaselineKind kind, double fps);

// Runs the baseline on joints [N,22,3] with mask [N,22] at fps. Returns [N,22,3] float64.
// Throws mdvae::Error for bad input (the filters' checks).
torch::Tensor RunBaseline(const BaselineParams& params, const torch::Tensor& joints, const torch::Tensor& mask,
                          double fps);

}  // namespace mdvae
