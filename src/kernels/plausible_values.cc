#include "kernels/plausible_values.h"

#include <cmath>

#include "common/error.h"

namespace mdvae {

void CheckCoordinatesWithinReach(const double* values, int64_t frames, int64_t per_frame, const std::string& name,
                                 const std::string& where, int64_t first_frame) {
  for (int64_t i = 0; i < frames * per_frame; ++i) {
    if (std::isfinite(values[i]) && std::abs(values[i]) > kMaxCoordinateMetres) {
      throw MakeError(where, "'", name, "' has a coordinate of ", values[i], " m at frame ", first_frame + i / per_frame,
                      ", beyond 1 km: not a body's motion (check the units)");
    }
  }
}

void CheckBetasPlausible(const double* betas, int64_t count, const std::string& name, const std::string& where) {
  for (int64_t k = 0; k < count; ++k) {
    if (!std::isfinite(betas[k]) || std::abs(betas[k]) > kMaxAbsBeta) {
      throw MakeError(where, "'", name, "' entry ", k, " is ", betas[k],
                      ": shape coefficients beyond +-10 are no body the model knows");
    }
  }
}

}  // namespace mdvae
