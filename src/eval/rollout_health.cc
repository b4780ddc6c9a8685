#include "eval/rollout_health.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/error.h"
#include "motion/motion_state.h"

namespace mdvae {

std::vector<RolloutSecond> RolloutHealthPerSecond(const torch::Tensor& joints, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps)) throw MakeError("rollout health", "fps must be > 0, got ", fps);
  if (joints.dim() != 3 || joints.size(0) < 2 || joints.size(1) != 22 || joints.size(2) != 3) {
    throw MakeError("rollout health", "joints must be [F>=2,22,3], got ", joints.sizes());
  }
  const auto j = joints.to(torch::kFloat64).contiguous();
  const int64_t frames = j.size(0);
  const auto speed = (j.slice(0, 1) - j.slice(0, 0, -1)).norm(2, -1).mean(-1) * fps;  // [F-1]
  const auto foot_z = LowestFootHeights(j);  // [F]
  const double floor = foot_z[0].item<double>();
  const auto per_second = std::max<int64_t>(1, static_cast<int64_t>(std::llround(fps)));
  std::vector<RolloutSecond> rows;
  for (int64_t begin = 0; begin + 1 < frames; begin += per_second) {
    const int64_t end = std::min(frames, begin + per_second + 1);  // frames [begin, end), steps between
    RolloutSecond r;
    r.start_s = static_cast<double>(begin) / fps;
    r.mean_joint_speed_mps = speed.slice(0, begin, end - 1).mean().item<double>();
    r.lowest_foot_m = foot_z.slice(0, begin, end).min().item<double>() - floor;
    rows.push_back(r);
  }
  return rows;
}

std::string RolloutHealthTable(const std::vector<RolloutSecond>& rows) {
  std::string out = "| from (s) | mean joint speed (m/s) | lowest foot vs start (m) |\n|---|---|---|\n";
  char line[128];
  for (const RolloutSecond& r : rows) {
    std::snprintf(line, sizeof line, "| %.1f | %.3f | %+.3f |\n", r.start_s, r.mean_joint_speed_mps, r.lowest_foot_m);
    out += line;
  }
  return out;
}

}  // namespace mdvae
