// Finding jumps in a take's motion: frames between which some joint moves further than a
// body could in one frame. Converted mocap often starts with an inserted reference pose
// (a T-pose) that the motion then leaves in a single frame; a prior trained on that jump
// learns teleporting, and a window starting there has a canonical frame from a pose the
// performer never held. The test is in the take's own units and rate: a step is a jump
// when its largest joint displacement exceeds both `max_heights_per_second` skeleton
// heights per second (8 is ~14 m/s for a 1.7 m body, above any joint's speed in human
// motion) and `min_ratio_to_median` times the take's median largest step.
#pragma once

#include <vector>

#include "bvh/bvh_clip.h"

namespace mdvae {

struct BvhJumpOptions {
  double max_heights_per_second = 8.0;
  double min_ratio_to_median = 10.0;
};

struct BvhContinuousRange {
  int begin = 0;           // first frame kept
  int end = 0;             // one past the last frame kept
  std::vector<int> jumps;  // every frame f whose step from f-1 is a jump, ascending
};

// The longest run of frames with no jump inside it (the earliest on ties); the whole
// clip when there is none. `height` is the skeleton's height in the clip's units
// (GuessBvhUnit(clip).height); throws mdvae::Error("<where>: ...") if it is not positive
// or the clip has no frames.
BvhContinuousRange LongestContinuousRange(const BvhClip& clip, double height, const std::string& where,
                                          const BvhJumpOptions& options = {});

// Frames [begin, end) of `clip` (same joints and rate).
BvhClip SliceBvhFrames(const BvhClip& clip, int begin, int end);

}  // namespace mdvae
