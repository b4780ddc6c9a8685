// A closed-form start for FitBodyToJoints: a body pose turned, joint by joint from the root
// out, so that every bone points at its target, each joint keeping its own twist. What the
// export fit starts from (denoise/export_fit.h): the decoder's rotations supply the twists,
// which joint positions do not determine, and the fused joints the bone directions, which
// the decoder's rotations miss by several centimetres. Levenberg-Marquardt then starts next
// to its optimum, so a couple of iterations do (each costs a Jacobian of the whole clip).
//
// Per frame, parents before children (the posed positions of the corrected parents):
//   root       trans so that joint 0 sits on its target; rotation turned by the weighted
//              Kabsch rotation of its children's bones onto theirs;
//   one child  turned by the shortest rotation taking the bone onto the target bone;
//   several    turned by the Kabsch rotation of the bones onto the target bones;
//   leaf       (no child among joints 0..21) its local rotation kept.
// A target bone runs from the joint's target (from its placed position where it has none, a
// zero weight) to the child's: the data's own bone direction, whatever the bones above missed.
// A target bone of zero length, or of zero weight at either end, leaves its joint as it was.
#pragma once

#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/fit_targets.h"

namespace mdvae {

// targets [N*kFitJoints*3] world metres, weights [N*kFitJoints] (empty: all 1; non-finite
// targets count as weight 0), frames [N] pose | trans, betas [kFitBetas]. Returns the turned
// frames (axis-angles of the local rotations, each nearest its input's equivalent).
std::vector<FrameParams> SwingBonesOntoJoints(const BodySkeleton& skeleton, const double* betas,
                                              const std::vector<double>& targets, const std::vector<double>& weights,
                                              const std::vector<FrameParams>& frames);

}  // namespace mdvae
