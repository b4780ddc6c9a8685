// A synthetic walk shared by the benchmarks: root turned upright (z up), every body joint
// swinging sinusoidally, forward translation at 0.5 m/s, mean shape, 30 Hz.
#pragma once

#include <torch/torch.h>

#include <cmath>

#include "motion/motion_sequence.h"

namespace mdvae::bench {

inline MotionSequence SyntheticWalk(int64_t n, double phase = 0.0) {
  MotionSequence s;
  const auto t = torch::arange(n, torch::kFloat64) / 30.0 + phase;
  s.root_orient = torch::zeros({n, 3}, torch::kFloat64);
  s.root_orient.select(1, 0).fill_(M_PI / 2);
  s.pose_body = 0.2 * torch::sin(2.0 * t.unsqueeze(1) + torch::arange(63, torch::kFloat64) * 0.1);
  s.trans = torch::stack({0.5 * t, torch::zeros_like(t), torch::full_like(t, 0.9)}, 1);
  s.betas = torch::zeros({0}, torch::kFloat64);
  s.fps = 30.0;
  return s;
}

}  // namespace mdvae::bench
