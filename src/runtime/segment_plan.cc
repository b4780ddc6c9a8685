#include "runtime/segment_plan.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace mdvae {
namespace {

constexpr double kWindowFps = 30.0;  // the stride's rate (motion/resample.h kDefaultTargetFps)

}  // namespace

std::vector<ClipSegment> PlanClipSegments(int64_t num_frames, int64_t segment_frames, int64_t margin_frames,
                                          int64_t align) {
  if (num_frames < 1) throw MakeError("clip segments", "need >= 1 frame, got ", num_frames);
  if (align < 1) throw MakeError("clip segments", "alignment must be >= 1 frame, got ", align);
  if (margin_frames < 0) throw MakeError("clip segments", "margin must be >= 0 frames, got ", margin_frames);
  const int64_t core = segment_frames / align * align;
  const int64_t margin = (margin_frames + align - 1) / align * align;
  if (segment_frames <= 0 || num_frames <= segment_frames || core < 1) return {{0, num_frames, 0, num_frames}};
  std::vector<ClipSegment> out;
  for (int64_t b = 0; b < num_frames; b += core) {
    int64_t e = std::min(num_frames, b + core);
    if (num_frames - e < margin) e = num_frames;  // a short remainder joins this core
    out.push_back({std::max<int64_t>(0, b - margin), std::min(num_frames, e + margin), b, e});
    if (e == num_frames) break;
  }
  return out;
}

std::vector<ClipSegment> PlanDenoiseSegments(int64_t n, double fps, double segment_seconds,
                                             double segment_margin_seconds, int64_t stride) {
  if (!(segment_seconds > 0) || segment_seconds * fps >= static_cast<double>(n)) return {{0, n, 0, n}};
  const double stride_frames = static_cast<double>(stride) * fps / kWindowFps;
  const int64_t align = std::abs(stride_frames - std::round(stride_frames)) < 1e-9
                            ? std::max<int64_t>(1, std::llround(stride_frames))
                            : 1;
  const auto frames = [&](double seconds) { return static_cast<int64_t>(std::llround(seconds * fps)); };
  return PlanClipSegments(n, frames(segment_seconds), frames(segment_margin_seconds), align);
}

void CheckSegmentSettings(double segment_seconds, double segment_margin_seconds, const std::string& where) {
  if (!(segment_seconds >= 0 && std::isfinite(segment_seconds))) {
    throw MakeError(where, "segment length must be >= 0 seconds (0: whole clips), got ", segment_seconds);
  }
  if (!(segment_margin_seconds >= 0) || (segment_seconds > 0 && segment_margin_seconds > segment_seconds)) {
    throw MakeError(where, "segment margin must be in [0, ", segment_seconds, "] seconds, got ",
                    segment_margin_seconds);
  }
}

}  // namespace mdvae
