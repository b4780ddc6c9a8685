// A tiny SMPL-format body for fitting tests: one vertex per joint at SMPL-like
// rest positions (J_regressor = identity), random shape directions, one-hot
// skinning. Enough for joint fitting, which never looks at the mesh.
#pragma once

#include <torch/torch.h>

#include "smpl/body_model_data.h"
#include "kernels/joint_names.h"

namespace mdvae::testing {

inline BodyModelData SyntheticBodyModelData(int num_betas = 16, uint64_t seed = 7) {
  // SMPL neutral rest joints (metres, y up, facing +z), rounded.
  static const double kRest[24][3] = {
      {0.00, -0.22, 0.03},  {0.07, -0.31, 0.02},  {-0.07, -0.31, 0.02}, {0.00, -0.11, 0.00},
      {0.10, -0.69, 0.02},  {-0.10, -0.69, 0.01}, {0.00, 0.02, 0.00},   {0.09, -1.09, -0.02},
      {-0.09, -1.09, -0.03}, {0.00, 0.07, 0.03},  {0.12, -1.15, 0.09},  {-0.11, -1.15, 0.10},
      {0.00, 0.29, -0.01},  {0.08, 0.20, -0.01},  {-0.08, 0.19, -0.01}, {0.01, 0.35, 0.04},
      {0.17, 0.23, -0.01},  {-0.17, 0.23, -0.02}, {0.43, 0.22, -0.03},  {-0.43, 0.22, -0.03},
      {0.68, 0.22, -0.03},  {-0.69, 0.22, -0.03}, {0.77, 0.21, -0.04},  {-0.77, 0.21, -0.04}};
  torch::manual_seed(seed);
  const int64_t n = 24;
  BodyModelData d;
  d.v_template = torch::empty({n, 3}, torch::kFloat64);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) d.v_template[j][k] = kRest[j][k];
  }
  d.shapedirs = 0.02 * torch::randn({n, 3, num_betas}, torch::kFloat64);
  d.posedirs = torch::zeros({n, 3, 9 * (n - 1)}, torch::kFloat64);
  d.j_regressor = torch::eye(n, torch::kFloat64);
  d.weights = torch::eye(n, torch::kFloat64);
  d.parents = SmplParents();
  d.faces = torch::tensor({0, 1, 2}, torch::kInt64).reshape({1, 3});
  d.gender = "neutral";
  return d;
}

}  // namespace mdvae::testing
