// The baseline every denoiser must beat: a Gaussian temporal smoother of the observed joints.
// Missing entries (mask 0 or not finite) are first filled per joint and coordinate by linear
// interpolation between the nearest observed frames (held constant before the first and after
// the last), then each trajectory is convolved with a Gaussian of sigma_frames frames, truncated
// at truncate * sigma and renormalised at the clip's ends (no padding bias towards zero).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace mdvae {

struct GaussianSmootherOptions {
  double sigma_frames = 2.0;  // kernel width in frames; tune it on a validation split
  double truncate = 3.0;      // kernel half-width in sigmas
};

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry). Returns [N,J,3] float64,
// finite wherever the joint is observed at least once (a joint never observed stays NaN).
// Throws mdvae::Error for bad shapes or sigma_frames <= 0.
torch::Tensor GaussianSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                   const GaussianSmootherOptions& options = {});

// Gaussian smoothing along dimension 0 of an [N, ...] tensor (every entry finite), the kernel
// truncated at truncate * sigma and renormalised at the ends. Returns float64, same shape.
torch::Tensor GaussianSmoothFrames(const torch::Tensor& values, double sigma_frames, double truncate = 3.0);
// The same on a raw row-major buffer in [n, columns] -> out [n, columns] (out must not alias in).
void GaussianSmoothRows(const double* in, int64_t n, int64_t columns, double sigma_frames, double truncate,
                        double* out);

// The unnormalised taps exp(-k^2 / 2 sigma^2), k = -ceil(truncate sigma)..ceil(truncate sigma);
// {1} for sigma 0.
std::vector<double> GaussianTaps(double sigma_frames, double truncate);

// The linear-interpolation fill used before smoothing, exposed for tests and other baselines.
torch::Tensor InterpolateMissingJoints(const torch::Tensor& joints, const torch::Tensor& observed);

}  // namespace mdvae
