// Small in-memory body models for the smpl tests.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "smpl/body_model_data.h"

namespace mdvae::testing {

// Three joints in a chain along +y (0,0,0) -> (0,1,0) -> (0,2,0), five
// vertices with hand-picked weights, two shape components, zero posedirs.
//   v0 (0,0,0)     root
//   v1 (0,1,0)     joint 1
//   v2 (0,2,0)     joint 1
//   v3 (0.5,1.5,0) half root, half joint 1
//   v4 (0,3,0)     joint 2
// J_regressor picks v0, v1, v2 so the joints sit on them.
inline BodyModelData TwoBoneModel() {
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  BodyModelData d;
  d.v_template = torch::tensor({0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 2.0, 0.0, 0.5, 1.5, 0.0,
                                0.0, 3.0, 0.0},
                               f64)
                     .reshape({5, 3});
  d.shapedirs = torch::zeros({5, 3, 2}, f64);
  d.shapedirs.select(2, 0).select(1, 1).fill_(0.1);  // beta0 stretches everything up 0.1
  d.shapedirs[4][0][1] = 0.3;                        // beta1 moves v4 along x
  d.posedirs = torch::zeros({5, 3, 18}, f64);
  d.j_regressor = torch::zeros({3, 5}, f64);
  d.j_regressor[0][0] = 1;
  d.j_regressor[1][1] = 1;
  d.j_regressor[2][2] = 1;
  d.weights = torch::tensor({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.5, 0.0, 0.0,
                             0.0, 1.0},
                            f64)
                  .reshape({5, 3});
  d.parents = {-1, 0, 1};
  d.faces = torch::tensor({0, 1, 3, 1, 2, 3, 2, 4, 3}, torch::kLong).reshape({3, 3});
  d.gender = "neutral";
  return d;
}

// Random dense model on the given tree (e.g. SMPL's 24 joints).
inline BodyModelData RandomModel(const std::vector<int64_t>& parents, int64_t V, int64_t B,
                                 int seed) {
  torch::manual_seed(seed);
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const int64_t J = static_cast<int64_t>(parents.size());
  BodyModelData d;
  d.v_template = torch::randn({V, 3}, f64);
  d.shapedirs = 0.1 * torch::randn({V, 3, B}, f64);
  d.posedirs = 0.05 * torch::randn({V, 3, 9 * (J - 1)}, f64);
  torch::Tensor r = torch::rand({J, V}, f64);
  d.j_regressor = r / r.sum(1, true);
  torch::Tensor w = torch::rand({V, J}, f64).pow(4);
  d.weights = w / w.sum(1, true);
  d.parents = parents;
  d.faces = torch::randint(0, V, {2 * V, 3}, torch::kLong);
  return d;
}

}  // namespace mdvae::testing
