// Regression's forward passes over a clip's windows and what it keeps of them (RunWindows in
// denoise/internal/regression_denoise.cc, on arrays): the decoded states x_0..x_T, M_beta of them, the
// noise variance E[v] = beta / (alpha - 1) averaged over x, y, z, and (for the per-frame
// fusion only) Eq. 11's estimate. float32 where the LibTorch path holds float32.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/rest_joints.h"
#include "nn/regression_network.h"
#include "runtime/clip_arrays.h"

namespace mdvae {

// All [W, L, ...] in each window's canonical frame, frames 0..T (denoise_result_assembly.h's
// WindowEstimates).
struct WindowEstimateArrays {
  int64_t count = 0, length = 0;
  std::vector<float> states;    // [W*L*D] decoded states
  std::vector<float> decoded;   // [W*L*66] M_beta(states), cm
  std::vector<float> fused;     // [W*L*66] Eq. 11 estimate, cm; empty unless per_frame
  std::vector<float> variance;  // [W*L*22] cm^2
};

// Passes of equal size of at most batch_size windows (a small last pass runs its GEMMs at a
// fraction of the rate); threads: RegressionNetwork::Forward's.
WindowEstimateArrays RunWindowArrays(const RegressionNetwork& network, const RestJointBasis& basis,
                                     const WindowArrays& windows, double decoder_variance_cm2, bool per_frame,
                                     int64_t batch_size, int threads);

}  // namespace mdvae
