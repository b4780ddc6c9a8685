// The one gap fill of the project: per point and coordinate, linear in time between the
// observed frames either side of a gap, held from the nearest observed frame before the first
// and after the last. The smoothing baseline, the denoiser's observation preparation, its
// canonical-frame smoothing and the temporal fusion's residual bridge all fill with it, so a
// gap means the same thing in each.
#pragma once

#include <cstdint>

namespace mdvae {

// values [frames, points, 3] row-major, observed [frames, points]: every unobserved entry of
// a point observed somewhere is filled in place; a point observed in no frame becomes NaN.
void FillGapsLinear(double* values, const bool* observed, int64_t frames, int64_t points);

}  // namespace mdvae
