// Per-window estimates -> the clip's 30 Hz result, on arrays: canonical windows back to the
// world, cross-faded (kernels/cross_fade.h), the final estimate fused with the observation
// (kernels/temporal_fusion.h, or the windows' own Eq. 11 estimate when the fusion is per
// frame), the stitched states unpacked into SMPL parameters. AssembleWindowFrames is the
// assembly itself: denoise/denoise_result_assembly.cc's AssembleDenoiseResult runs it on its
// tensors' float64 rows, the runtime on its arrays (AssembleResultArrays).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/canonical_transform.h"
#include "kernels/temporal_fusion.h"
#include "runtime/clip_arrays.h"
#include "runtime/result_arrays.h"
#include "runtime/window_estimates.h"

namespace mdvae {

// The clip and its windows as the assembly reads them (float64 rows [count*L*...] of each
// window's estimates; `fused` may be null unless fusion.PerFrame()).
struct WindowFrames {
  int64_t frames = 0;                          // N of the clip
  const double* joints = nullptr;              // [N*66] the clip's observation, metres world
  const double* mask = nullptr;                // [N*22] 1 = observed
  const std::vector<int64_t>* starts = nullptr;
  const std::vector<CanonicalTransform>* transforms = nullptr;
  int64_t length = 0;                          // L
  const double* states = nullptr;              // [W*L*D]
  const double* decoded = nullptr;             // [W*L*66] cm, canonical
  const double* fused = nullptr;               // [W*L*66] cm, canonical
  const double* variance = nullptr;            // [W*L*22] cm^2
};

// Fills r's frames, fps (30), joints, decoded_joints, noise_variance and motion (root_orient,
// pose_body, trans; betas left to the caller). Throws "stitch: ..." (StitchWindows' messages)
// for unsorted starts, a window past the clip or a frame no window covers, and "<where>:
// per-frame fusion without the windows' estimate".
void AssembleWindowFrames(const WindowFrames& in, const TemporalFusionOptions& fusion, const std::string& where,
                          ResultArrays* r);

// AssembleWindowFrames of a runtime clip (result at 30 Hz; mask and betas the clip's).
ResultArrays AssembleResultArrays(const ClipArrays& clip, const WindowArrays& windows,
                                  const WindowEstimateArrays& estimates, const TemporalFusionOptions& fusion);

}  // namespace mdvae
