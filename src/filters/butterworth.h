// Zero-phase Butterworth low-pass: a digital Butterworth filter of `order` (bilinear
// transform of the analog prototype, cutoff pre-warped so that the digital filter is 3 dB
// down at cutoff_hz), run forward and then backward over the clip (filtfilt). The two passes
// cancel the phase (no lag) and square the magnitude: |H(f)|^2, 1/2 (-6 dB) at the cutoff.
// The filter is a cascade of second-order sections (one first-order section for an odd order)
// in transposed direct form II.
// Edges: the line through the clip's end samples is removed first and added back after (a
// low-pass passes a line; removed, it leaves no start-up transient: constants and lines pass
// exactly); the rest, zero at both ends, is extended at each end by its odd reflection
// (as scipy.signal.filtfilt does) over min(N-1, max(3 (order+1), fps/cutoff)) frames (at least
// one cutoff period, so the start-up transient dies out before the clip), and each pass starts
// from the filter's steady state for its first sample.
#pragma once

#include <torch/torch.h>

#include <vector>

namespace mdvae {

struct ButterworthOptions {
  int order = 2;           // 1..8 (per pass; the zero-phase response is of order 2 x order)
  double cutoff_hz = 4.0;  // -3 dB per pass; below fps / 2

  // Throws mdvae::Error("<where>: ...") for an order outside 1..8 or a cutoff outside (0, fps/2).
  void Validate(const char* where, double fps) const;
};

// One section: y = b0 x + b1 x' + b2 x'' - a1 y' - a2 y'' (b2 = a2 = 0 for first order).
struct FilterSection {
  double b0, b1, b2, a1, a2;
};

// The sections of the low-pass filter at sampling rate fps.
std::vector<FilterSection> ButterworthSections(const ButterworthOptions& options, double fps);

// |H(e^{i 2 pi f / fps})| of ONE pass of the cascade (the zero-phase filter's is its square).
double CascadeMagnitude(const std::vector<FilterSection>& sections, double frequency_hz, double fps);

// Forward-backward filtering of one trajectory (every sample finite), edges as above.
std::vector<double> ZeroPhaseFilter(const std::vector<double>& values, const std::vector<FilterSection>& sections,
                                    int pad_frames);

// The padding this filter uses for an N-frame clip (above).
int ButterworthPadFrames(const ButterworthOptions& options, double fps, int frames);

// One trajectory at `fps`.
std::vector<double> ButterworthSmooth(const std::vector<double>& values, double fps, const ButterworthOptions& options);

// joints [N,J,3], observed [N,J] bool (undefined: every finite entry): gaps filled as
// motion/gap_fill.h does, then each track filtered. Returns [N,J,3] float64 (a joint never
// observed stays NaN). Throws for bad shapes or options.
torch::Tensor ButterworthJoints(const torch::Tensor& joints, const torch::Tensor& observed, double fps,
                                const ButterworthOptions& options = {});

}  // namespace mdvae
