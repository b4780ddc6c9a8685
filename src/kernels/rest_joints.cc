#include "kernels/rest_joints.h"

#include <algorithm>

namespace mdvae {

void RestJointsAt(const RestJointBasis& basis, const double* betas, int64_t count, double* rest) {
  const int64_t k = std::min(count, basis.betas);
  for (int64_t i = 0; i < basis.joints * 3; ++i) {
    double v = basis.base[i];
    const double* d = basis.directions.data() + i * basis.betas;
    for (int64_t c = 0; c < k; ++c) v += d[c] * betas[c];
    rest[i] = basis.round_to_float ? static_cast<double>(static_cast<float>(v)) : v;
  }
}

}  // namespace mdvae
