// Shared by the eval tests: a tiny 24-joint body model whose vertices are its
// joints, and simple sequences (ErrorOf comes from test_support.h).
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <string>

#include "motion/motion_sequence.h"
#include "smpl/body_model.h"
#include "smpl/body_model_data.h"
#include "kernels/joint_names.h"
#include "test_support.h"

namespace mdvae::testing {

// SMPL tree, y up, one vertex on each joint (identity regressor and skinning),
// two shape directions, no pose blend shapes. Feet (7,8,10,11) lowest.
inline BodyModelData EvalBodyData() {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const std::vector<int64_t>& parents = SmplParents();
  const int64_t j = static_cast<int64_t>(parents.size());
  torch::Tensor rest = torch::zeros({j, 3}, f64);
  rest[0] = torch::tensor({0.0, 0.9, 0.0}, f64);
  for (int64_t k = 1; k < j; ++k) {
    const double a = 0.9 * static_cast<double>(k);
    rest[k] = rest[parents[k]] + torch::tensor({0.1 * std::sin(a), 0.12 * std::cos(1.7 * a), 0.04 * std::sin(2.3 * a)}, f64);
  }
  BodyModelData d;
  d.v_template = rest;
  d.shapedirs = torch::zeros({j, 3, 2}, f64);
  d.shapedirs.select(2, 0).select(1, 1).copy_(0.05 * rest.select(1, 1));  // height
  d.shapedirs.select(2, 1).select(1, 0).fill_(0.01);
  d.posedirs = torch::zeros({j, 3, 9 * (j - 1)}, f64);
  d.j_regressor = torch::eye(j, f64);
  d.weights = torch::eye(j, f64);
  d.parents = parents;
  d.faces = torch::tensor({0, 1, 2, 3, 4, 5}, torch::kLong).reshape({2, 3});
  d.gender = "neutral";
  return d;
}

inline BodyModel EvalBody() { return BodyModel(EvalBodyData(), torch::kFloat64); }

// A smooth walking-like sequence (z-up world via root_orient x +90 deg), SMPL hands.
inline MotionSequence WavySequence(int64_t n, double fps) {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const torch::Tensor t = torch::arange(n, f64).unsqueeze(1) / fps;
  MotionSequence s;
  s.root_orient = torch::cat({torch::full({n, 1}, M_PI / 2, f64), 0.2 * torch::sin(t), torch::zeros({n, 1}, f64)}, 1);
  torch::Tensor phase = torch::arange(63, f64).unsqueeze(0) * 0.37;
  s.pose_body = 0.3 * torch::sin(2.0 * t + phase);
  s.pose_hand = torch::zeros({n, 6}, f64);
  s.trans = torch::cat({0.8 * t, 0.1 * torch::cos(t), torch::full({n, 1}, 0.05, f64)}, 1);
  s.betas = torch::tensor({0.5, -0.3}, f64);
  s.fps = fps;
  s.gender = "neutral";
  return s;
}

}  // namespace mdvae::testing
