// The per-clip IK work of regression mode on buffers: a clip's world DVAE states from the
// analytic IK of its joints, and the canonical frames of its smoothed joints (why each:
// denoise/internal/analytic_clip_states.h, which wraps these for tensors; the runtime calls them
// directly). LibTorch-free.
//
// The float32 roundings of the torch path are kept: the IK reads the joints as the body's
// dtype holds them ((float(y) * 100) / 100 for a float32 body), the betas rounded to float32
// (basis.round_to_float) and rest joints as RestJointsAt gives them.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/analytic_joint_ik.h"
#include "kernels/canonical_transform.h"
#include "kernels/rest_joints.h"

namespace mdvae {

// basis: the body's first 22 joints; joints [n*22*3] metres (filled, finite), weights [n*22]
// (0 = no data term), betas [k] -> world states [n*D] float32 (kernels/state_layout.h): trans
// and joint slots in cm from the IK's FK, the 6D blocks the IK's rotation matrices' columns.
std::vector<float> AnalyticIkStateFrames(const RestJointBasis& basis, const double* joints, const double* weights,
                                         int64_t n, const double* betas, int64_t k, const FrameRangeRunner& run = {});

// The canonicalising transform of every frame from the root of the analytic IK of the
// joints smoothed by a Gaussian of sigma_frames (> 0): entries with weight 0 or not finite
// are filled linearly in time first (kernels/gap_fill.h), joints never observed keep their
// values. Same inputs as above.
std::vector<CanonicalTransform> SmoothedRootCanonicalTransformFrames(const RestJointBasis& basis,
                                                                     const double* joints, const double* weights,
                                                                     int64_t n, const double* betas, int64_t k,
                                                                     double sigma_frames,
                                                                     const FrameRangeRunner& run = {});

}  // namespace mdvae
