// Long clips in segments: a joint observation longer than DenoiseOptions::segment_seconds is
// denoised as overlapping segments, and the middle of each ("core") is kept, so that a clip of
// any length needs the working memory of one segment (windows, their estimates, the fusion and
// the export fit: about 24 KB per 30 Hz frame in regression mode) on top of its input and
// output arrays, instead of that working memory for the whole clip.
//
// Every stage after the body shape is local in time: a window sees T+1 frames, the canonical
// frames and the fusion a few frames either side, the export fit one frame (and its
// predecessor's twists). So with a margin of context longer than a window on each side of a
// core, and cores that start where the whole clip's windows start, the kept frames come out as
// they would from the whole clip. The shape is fitted once to the whole clip beforehand. What
// can differ: a gap in the observation longer than the margin that spans a seam (each segment
// fills its own gaps), and optimize mode, whose one Ceres solve per segment ends elsewhere than
// one solve over the clip.
#pragma once

#include <cstdint>
#include <vector>

#include "denoise/denoise_result.h"
#include "denoise/observation.h"
#include "runtime/segment_plan.h"  // ClipSegment, PlanClipSegments

namespace mdvae {

// Frames [begin, end) of every per-frame array of a result, copied (so that the rest of the
// segment's arrays can be freed); fps, runtime, betas and gender kept.
DenoiseResult SliceDenoiseResult(const DenoiseResult& r, int64_t begin, int64_t end);

// The results of consecutive segments' cores as one (per-frame arrays concatenated in order;
// the rest from the first). Throws mdvae::Error("clip segments: ...") for no parts.
DenoiseResult ConcatDenoiseResults(const std::vector<DenoiseResult>& parts);

}  // namespace mdvae
