// The one-euro filter (Casiez, Roussel & Vogel, CHI 2012): a causal exponential smoother
// whose cutoff rises with the signal's speed, so slow motion is smoothed hard (little
// jitter) and fast motion lightly (little lag). Per sample, dt apart, as the authors'
// reference implementation:
//   alpha(fc) = 1 / (1 + tau / dt),  tau = 1 / (2 pi fc)
//   dx_t  = (x_t - xhat_{t-1}) / dt,     dxhat_t = dxhat_{t-1} + alpha(d_cutoff) (dx_t - dxhat_{t-1})
//   fc_t  = min_cutoff + beta |dxhat_t|,  xhat_t = xhat_{t-1} + alpha(fc_t) (x_t - xhat_{t-1})
// with xhat = x and dxhat = 0 at the first sample. Each coordinate is filtered on its own.
// A missing sample is no sample: the output holds the last estimate, and the next observed
// sample's dt spans the gap. Frames before the first observation take its value (the only
// non-causal step, so that every frame has an estimate).
#pragma once

#include <torch/torch.h>

#include <vector>

namespace mdvae {

struct OneEuroOptions {
  double min_cutoff_hz = 1.0;  // cutoff at rest (Hz): lower = smoother, more lag
  double beta = 0.0;           // cutoff increase per unit speed (Hz per m/s): higher = less lag when fast
  double d_cutoff_hz = 1.0;    // cutoff of the speed estimate (Hz)

  // Throws mdvae::Error("<where>: ...") for a cutoff <= 0 or beta < 0.
  void Validate(const char* where) const;
};

// One trajectory at `fps`; observed[t] false: values[t] is not read.
std::vector<double> OneEuroFilterTrack(const std::vector<double>& values, const std::vector<bool>& observed,
                                       double fps, const OneEuroOptions& options);

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry). Returns [N,J,3] float64
// (a joint never observed stays NaN). Throws for bad shapes, options or fps <= 0.
torch::Tensor OneEuroJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                            const OneEuroOptions& options = {});

}  // namespace mdvae
