#include "motion/gap_fill.h"

#include <cmath>

#include "common/error.h"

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

torch::Tensor InterpolateMissingJoints(const torch::Tensor& joints, const torch::Tensor& observed) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(2) != 3) {
    throw MakeError("InterpolateMissingJoints", "joints must be [N,J,3], got ",
                    joints.defined() ? joints.sizes() : c10::IntArrayRef{});
  }
  auto mask = torch::isfinite(joints).all(-1);
  if (observed.defined()) {
    if (observed.sizes() != mask.sizes()) {
      throw MakeError("InterpolateMissingJoints", "mask must be ", mask.sizes(), ", got ", observed.sizes());
    }
    mask = mask.logical_and(observed.to(torch::kBool));
  }
  mask = mask.contiguous();
  auto out = joints.to(torch::kFloat64).contiguous().clone();
  FillGapsLinear(out.data_ptr<double>(), mask.data_ptr<bool>(), out.size(0), out.size(1));
  return out;
}

}  // namespace mdvae
