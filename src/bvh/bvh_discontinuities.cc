#include "bvh/bvh_discontinuities.h"

#include <algorithm>
#include <cmath>

#include "bvh/bvh_forward_kinematics.h"
#include "common/error.h"

namespace mdvae {

BvhContinuousRange LongestContinuousRange(const BvhClip& clip, double height, const std::string& where,
                                          const BvhJumpOptions& options) {
  const int n = clip.num_frames();
  if (n == 0) throw Error(where, "the take has no frames");
  if (!(height > 0) || !std::isfinite(height)) throw MakeError(where, "skeleton height must be positive, got ", height);
  BvhContinuousRange range;
  range.end = n;
  if (n < 2) return range;
  const std::vector<Eigen::Matrix3Xd> positions = BvhForwardKinematics(clip);
  std::vector<double> steps(n, 0.0);  // steps[f]: largest joint displacement from f-1 to f
  for (int f = 1; f < n; ++f) steps[f] = (positions[f] - positions[f - 1]).colwise().norm().maxCoeff();
  std::vector<double> sorted(steps.begin() + 1, steps.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double limit = std::max(options.max_heights_per_second * height * clip.frame_time,
                                options.min_ratio_to_median * median);
  for (int f = 1; f < n; ++f) {
    if (steps[f] > limit) range.jumps.push_back(f);
  }
  // Segments between jumps: [0, j1), [j1, j2), ..., [jk, n).
  int start = 0, best_begin = 0, best_end = 0;
  std::vector<int> cuts = range.jumps;
  cuts.push_back(n);
  for (int cut : cuts) {
    if (cut - start > best_end - best_begin) {
      best_begin = start;
      best_end = cut;
    }
    start = cut;
  }
  range.begin = best_begin;
  range.end = best_end;
  return range;
}

BvhClip SliceBvhFrames(const BvhClip& clip, int begin, int end) {
  if (begin < 0 || end > clip.num_frames() || begin >= end) {
    throw MakeError("SliceBvhFrames", "frames [", begin, ", ", end, ") outside a take of ", clip.num_frames());
  }
  BvhClip out = clip;
  out.frames = clip.frames.middleRows(begin, end - begin);
  return out;
}

}  // namespace mdvae
