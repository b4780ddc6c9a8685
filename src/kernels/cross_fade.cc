#include "kernels/cross_fade.h"

#include <algorithm>

namespace mdvae {

std::vector<double> CrossFadeWeightRows(const std::vector<int64_t>& starts, int64_t window_length) {
  const int64_t w = static_cast<int64_t>(starts.size());
  std::vector<double> weights(static_cast<size_t>(w * window_length), 1.0);
  for (int64_t k = 0; k < w; ++k) {
    const int64_t prev = k > 0 ? std::max<int64_t>(0, starts[k - 1] + window_length - starts[k]) : 0;
    const int64_t next = k + 1 < w ? std::max<int64_t>(0, starts[k] + window_length - starts[k + 1]) : 0;
    for (int64_t i = 0; i < window_length; ++i) {
      double v = 1.0;
      if (prev > 0) v = std::min(v, static_cast<double>(i + 1) / static_cast<double>(prev + 1));
      if (next > 0) v = std::min(v, static_cast<double>(window_length - i) / static_cast<double>(next + 1));
      weights[k * window_length + i] = v;
    }
  }
  return weights;
}

}  // namespace mdvae
