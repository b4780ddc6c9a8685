// The Gaussian kernel in time: the denoiser's canonical-frame smoothing and temporal fusion,
// and eval/'s smoothing baseline, all convolve with it. Along dimension 0 (frames), truncated
// at truncate * sigma and renormalised at the clip's ends, so there is no padding bias
// towards zero at either end.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

// The kernel half-width in sigmas that every caller uses unless it says otherwise.
constexpr double kDefaultGaussianTruncate = 3.0;

// The unnormalised taps exp(-k^2 / 2 sigma^2), k = -ceil(truncate sigma)..ceil(truncate sigma);
// {1} for sigma 0.
std::vector<double> GaussianTaps(double sigma_frames, double truncate);

// Gaussian smoothing along the rows of a raw row-major buffer [n, columns] -> out [n, columns]
// (out must not alias in).
void GaussianSmoothRows(const double* in, int64_t n, int64_t columns, double sigma_frames, double truncate,
                        double* out);

}  // namespace mdvae
