// The sampling grid of every resampler (motion/resample.h documents it): output frame k at
// input coordinate s_k = k * src_fps / dst_fps, snapped to an input frame within 1e-9 and
// clamped to the last; by default every frame within the input's time span, or exactly
// n_out frames. LibTorch-free: the tensor resamplers and the runtime share it.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

struct ResampleGrid {
  std::vector<int64_t> lo;    // [M] floor(s)
  std::vector<int64_t> hi;    // [M] min(lo + 1, N - 1)
  std::vector<double> alpha;  // [M] s - lo (exactly 0 on input frames)
  int64_t size() const { return static_cast<int64_t>(lo.size()); }
};

ResampleGrid MakeResampleGrid(int64_t num_frames, double src_fps, double dst_fps, int64_t n_out = -1);

// Rows of in [N, columns] blended onto the grid: out [M, columns], exact copies where alpha
// is 0, else x0 + alpha (x1 - x0) (ResampleLinear's formula in float64).
std::vector<double> ResampleRows(const double* in, int64_t columns, const ResampleGrid& grid);

}  // namespace mdvae
