// Shared by the motion tests: random sequences and a tiny 24-joint body model
// (ErrorOf comes from test_support.h).
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <string>

#include "motion/motion_sequence.h"
#include "smpl/body_model_data.h"
#include "kernels/joint_names.h"
#include "test_support.h"

namespace mdvae::testing {

// Random rotations with angles below ~2.5 rad (axis-angle unique), random trans.
inline MotionSequence RandomSequence(int64_t n, double fps, int64_t hand_width, uint64_t seed,
                                     int64_t num_betas = 10) {
  torch::manual_seed(seed);
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  MotionSequence s;
  s.root_orient = (torch::rand({n, 3}, f64) - 0.5) * 2.8;
  s.pose_body = (torch::rand({n, 63}, f64) - 0.5) * 2.8;
  if (hand_width > 0) s.pose_hand = (torch::rand({n, hand_width}, f64) - 0.5) * 2.8;
  s.trans = torch::randn({n, 3}, f64);
  s.betas = torch::randn({num_betas}, f64);
  s.fps = fps;
  s.gender = "female";
  return s;
}

// A 24-joint SMPL-tree model with one vertex on each joint (identity regressor and
// skinning), a pelvis away from the origin, shape directions that move the rest joints
// (including the pelvis), and no pose blend shapes.
inline BodyModelData TinyBodyModelData(int64_t num_betas = 4) {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const std::vector<int64_t>& parents = SmplParents();
  const int64_t j = static_cast<int64_t>(parents.size());
  torch::Tensor rest = torch::zeros({j, 3}, f64);
  rest[0] = torch::tensor({0.01, 0.92, 0.03}, f64);  // pelvis, y up
  for (int64_t k = 1; k < j; ++k) {
    // Deterministic, distinct offsets from the parent (about 0.1-0.2 m).
    const double a = 0.7 * static_cast<double>(k);
    rest[k] = rest[parents[k]] +
              torch::tensor({0.12 * std::sin(a), 0.15 * std::cos(1.3 * a), 0.05 * std::sin(2.1 * a)}, f64);
  }
  BodyModelData d;
  d.v_template = rest;
  d.shapedirs = torch::sin(torch::arange(j * 3 * num_betas, f64).reshape({j, 3, num_betas}) * 0.37) * 0.02;
  d.posedirs = torch::zeros({j, 3, 9 * (j - 1)}, f64);
  d.j_regressor = torch::eye(j, f64);
  d.weights = torch::eye(j, f64);
  d.parents = parents;
  d.faces = torch::tensor({0, 1, 2}, torch::kInt64).reshape({1, 3});
  d.gender = "neutral";
  return d;
}


}  // namespace mdvae::testing
