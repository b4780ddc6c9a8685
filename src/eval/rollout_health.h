// Whether a motion drawn from the prior stays alive and on the ground (issue: a prior's
// rollout should neither freeze nor sink through the floor). Reported per second of a
// sequence by `mdvae sample`.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace mdvae {

struct RolloutSecond {
  double start_s = 0.0;               // the second's first frame, in seconds
  double mean_joint_speed_mps = 0.0;  // |j_{t+1} - j_t| * fps, mean over joints and steps
  double lowest_foot_m = 0.0;         // min z of the four foot joints, minus the start's
};

// joints [F,22,3] (metres, z up, F >= 2), per second of frames at `fps` (the last second may
// be shorter; a second needs one step). The floor is the lowest foot joint of frame 0, so
// lowest_foot_m < 0 means the feet went below where they started. Throws mdvae::Error on
// shapes or fps <= 0.
std::vector<RolloutSecond> RolloutHealthPerSecond(const torch::Tensor& joints, double fps);

// A markdown table of the rows (one line per second).
std::string RolloutHealthTable(const std::vector<RolloutSecond>& rows);

}  // namespace mdvae
