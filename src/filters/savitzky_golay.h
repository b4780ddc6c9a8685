// Savitzky-Golay smoothing (Savitzky & Golay 1964): each frame becomes the value at that
// frame of the least-squares polynomial of degree `order` through the `window` frames
// around it. Inside the clip that is a fixed convolution (for window 5, order 2:
// (-3, 12, 17, 12, -3) / 35); within half a window of either end the polynomial fitted to the
// first (last) `window` frames is evaluated at the end frames themselves (scipy's
// mode="interp"), so the ends keep the polynomial exactness instead of being padded.
// A clip shorter than the window is fitted as one polynomial of degree min(order, N-1).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace mdvae {

struct SavitzkyGolayOptions {
  int window = 9;  // frames, odd, > order
  int order = 2;   // polynomial degree, >= 0

  // Throws mdvae::Error("<where>: ...") for an even window or order >= window.
  void Validate(const char* where) const;
};

// The window x window matrix H of the fit: row r holds the weights that give the fitted
// polynomial's value at window frame r from the window's samples (row window/2: the interior
// convolution's coefficients).
std::vector<std::vector<double>> SavitzkyGolayWeights(int window, int order);

// One trajectory, every sample finite.
std::vector<double> SavitzkyGolaySmooth(const std::vector<double>& values, const SavitzkyGolayOptions& options);

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry): gaps filled as
// motion/gap_fill.h does (eval/gaussian_smoother.h likewise), then each track smoothed.
// Returns [N,J,3] float64 (a joint never observed stays NaN). Throws for bad shapes or options.
torch::Tensor SavitzkyGolayJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                  const SavitzkyGolayOptions& options = {});

}  // namespace mdvae
