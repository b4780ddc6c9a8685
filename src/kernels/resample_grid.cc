#include "kernels/resample_grid.h"

#include <algorithm>
#include <cmath>

namespace mdvae {

ResampleGrid MakeResampleGrid(int64_t num_frames, double fps, double target_fps, int64_t n_out) {
  ResampleGrid g;
  std::vector<int64_t>& lo = g.lo;
  std::vector<int64_t>& hi = g.hi;
  std::vector<double>& alpha = g.alpha;
  constexpr double kSnap = 1e-9;  // input-frame units; removes k*fps/target rounding
  const double last = static_cast<double>(num_frames - 1);
  for (int64_t k = 0; n_out < 0 || k < n_out; ++k) {
    // k * fps is exact for integer rates, so s is the correctly rounded quotient.
    double s = static_cast<double>(k) * fps / target_fps;
    if (n_out < 0 && s > last + kSnap) break;
    s = std::min(s, last);
    const double nearest = std::round(s);
    if (std::abs(s - nearest) < kSnap) s = nearest;
    const int64_t i = std::min(static_cast<int64_t>(std::floor(s)), num_frames - 1);
    lo.push_back(i);
    hi.push_back(std::min(i + 1, num_frames - 1));
    alpha.push_back(s - static_cast<double>(i));
  }
  return g;
}

std::vector<double> ResampleRows(const double* in, int64_t columns, const ResampleGrid& g) {
  std::vector<double> out(static_cast<size_t>(g.size() * columns));
  for (int64_t k = 0; k < g.size(); ++k) {
    const double a = g.alpha[k];
    const double* x0 = in + g.lo[k] * columns;
    const double* x1 = in + g.hi[k] * columns;
    double* o = out.data() + k * columns;
    for (int64_t c = 0; c < columns; ++c) o[c] = a == 0 ? x0[c] : x0[c] + a * (x1[c] - x0[c]);
  }
  return out;
}

}  // namespace mdvae
