// Closed-form inverse kinematics from 3D body joints: the start of the joint IK
// (denoise/joint_ik.h) and, with zero refinement iterations, the whole IK of regression
// mode. Per frame, walking the kinematic tree from the root:
//  - root rotation: weighted Kabsch of the rest pelvis, hips and spine1 onto the observed
//    ones (the whole observed body when fewer than 3 of those are observed); the pelvis
//    stands at its observation (else where the rigid fit puts it);
//  - a joint with one child: the minimal (swing) rotation taking the rest bone direction,
//    in the parent's posed frame, onto the direction from the joint's FK position to the
//    observed child;
//  - a joint with several children (spine3, the pelvis' subtree roots): rotation-only
//    weighted Kabsch of the rest child offsets onto the observed ones (one observed child:
//    the swing as above);
//  - leaves, and joints whose children are all missing: identity (they keep the parent's
//    orientation). Twists about a bone are unobservable from joints and stay at zero.
// Weights are the visibility mask (0 = no data); the result is finite for any finite input.
// Plain loops over frames, not torch ops: a frame is ~100 tiny 3x3 problems, which eager
// torch would run as thousands of dispatch-bound ops. LibTorch-free (the runtime's IK);
// denoise/internal/analytic_joint_ik.h has the tensor form.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

namespace mdvae {

// Runs frames(begin, end) over all of [0, n), in any chunking and on any threads.
using FrameRangeRunner = std::function<void(int64_t n, const std::function<void(int64_t, int64_t)>& frames)>;

// The same solve on contiguous float64 buffers, for callers that already hold plain arrays:
// rest [J*3], joints [N*J*3], weights [N*J] -> rotations [N*J*9] (row-major 3x3), trans [N*3]
// and, when `positions` is not null, the joints' posed positions [N*J*3] (the FK of the
// rotations and trans, which the walk computes anyway; with root_only only joint 0's is
// set). `parents` must be in parent-first order (not checked here).
// `run` (when set) runs frames(begin, end) over [0, n) in chunks, e.g. on threads (frames are
// independent); unset: one call on this thread.
void AnalyticJointIkFrames(const std::vector<int64_t>& parents, const double* rest, const double* joints,
                           const double* weights, int64_t n, bool root_only, double* rotations, double* trans,
                           double* positions = nullptr, const FrameRangeRunner& run = {});

}  // namespace mdvae
