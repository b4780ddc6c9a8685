// Long clips in segments: where a joint observation longer than a segment is cut (why and
// what stays exact: denoise/clip_segments.h). LibTorch-free, so that the runtime's
// mdvae-denoise and the LibTorch path's Denoise plan the same segments.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

struct ClipSegment {
  int64_t begin = 0, end = 0;            // the input frames denoised together
  int64_t core_begin = 0, core_end = 0;  // those of them kept
};

// Cores of segment_frames frames (the last takes the rest; one of under `margin_frames` joins
// the core before it), each widened by margin_frames on both sides within [0, num_frames). Core
// bounds and margins are multiples of `align` (segment_frames rounded down, margin_frames up),
// so every segment starts on the whole clip's window grid. One segment when num_frames <=
// segment_frames or segment_frames <= 0. Throws mdvae::Error("clip segments: ...") for
// num_frames < 1, align < 1 or margin_frames < 0.
std::vector<ClipSegment> PlanClipSegments(int64_t num_frames, int64_t segment_frames, int64_t margin_frames,
                                          int64_t align);

// The segments of an observation of num_frames frames at `fps` denoised with windows
// `stride` frames apart at 30 Hz: cores of segment_seconds with segment_margin_seconds of
// context (DenoiseOptions' fields of those names), starting on the window grid when the stride
// is a whole number of input frames (30 Hz: multiples of 15). One segment (the whole clip)
// when segment_seconds is 0 or the clip is no longer.
std::vector<ClipSegment> PlanDenoiseSegments(int64_t num_frames, double fps, double segment_seconds,
                                             double segment_margin_seconds, int64_t stride);

// Throws "<where>: segment length must be >= 0 seconds (0: whole clips), got S" and "<where>:
// segment margin must be in [0, S] seconds, got M" (DenoiseOptions' and RuntimeDenoiseOptions'
// Validate).
void CheckSegmentSettings(double segment_seconds, double segment_margin_seconds, const std::string& where);

}  // namespace mdvae
