#include "kernels/gap_fill.h"

#include <cmath>

namespace mdvae {

void FillGapsLinear(double* p, const bool* m, int64_t N, int64_t J) {
  for (int64_t j = 0; j < J; ++j) {
    int64_t prev = -1;  // last observed frame
    for (int64_t t = 0; t <= N; ++t) {
      if (t < N && !m[t * J + j]) continue;
      // Frames prev+1 .. t-1 are missing: interpolate between prev and t (or hold an end).
      for (int64_t u = prev + 1; u < t; ++u) {
        for (int64_t c = 0; c < 3; ++c) {
          const double a = prev >= 0 ? p[(prev * J + j) * 3 + c] : NAN;
          const double b = t < N ? p[(t * J + j) * 3 + c] : NAN;
          double v;
          if (prev < 0 && t >= N) v = NAN;  // never observed
          else if (prev < 0) v = b;
          else if (t >= N) v = a;
          else v = a + (b - a) * static_cast<double>(u - prev) / static_cast<double>(t - prev);
          p[(u * J + j) * 3 + c] = v;
        }
      }
      prev = t;
    }
  }
}

}  // namespace mdvae
