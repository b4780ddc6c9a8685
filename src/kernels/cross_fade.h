// The linear cross-fade of overlapping windows (motion/windows.h CrossFadeWeights and
// StitchWindows use it; so does the runtime's result assembly). LibTorch-free.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

// Weights [W*L] of windows of L frames at `starts` (sorted): a window's weight rises from
// 1/(o+1) to 1 over its overlap o with the previous window and falls symmetrically over its
// overlap with the next, so two overlapping windows' weights sum to 1 frame by frame.
std::vector<double> CrossFadeWeightRows(const std::vector<int64_t>& starts, int64_t window_length);

}  // namespace mdvae
