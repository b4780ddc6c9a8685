// Joint positions leave one rotation per bone free: turning a joint j about the bone to its only
// child c by an angle a, and c by the inverse turn, keeps every joint where it was (c lies on the
// axis, and c's world orientation does not change). How that twist is split between j and c is
// decided in a frame-by-frame fit only by its plausibility anchor, and where the anchor itself
// turns between frames (the decoder's spine, whose two upper joints bend against each other) the
// split flips from one frame to the next: a spinning joint in the written animation that no
// joint position shows.
//
// ContinueTwists walks the frames in order; where j's or c's local rotation turns by more than
// max_step_rad from the previous (already continued) frame's, it re-splits the twist with the
// angle a that brings the two rotations nearest the previous frame's (in the chordal distance,
// |R - P|_F^2, for which that angle is closed-form). In a chain of single-child joints
// (spine, limbs) the links are re-split greedily, the one that gains most first, until no link
// with a jump gains. Joint positions are unchanged up to rounding, so the fit's joint error is too.
#pragma once

#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/fit_targets.h"

namespace mdvae {

struct TwistContinuitySummary {
  int64_t resplits = 0;  // re-splits made (a frame's link may count more than once)
};

// frames [N] pose | trans; rest: SkeletonRestJoints of the clip's betas; max_step_rad > 0.
void ContinueTwists(const BodySkeleton& skeleton, const std::vector<double>& rest, double max_step_rad,
                    std::vector<FrameParams>* frames, TwistContinuitySummary* summary = nullptr);

}  // namespace mdvae
