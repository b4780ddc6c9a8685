// A BodySkeleton (bodyfit/body_skeleton.h, LibTorch-free) from LibTorch tensors or a body
// model file's data.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "bodyfit/body_skeleton.h"

namespace mdvae {

struct BodyModelData;

// From rest joints [J,3] and their shape directions [J,3,B] (BodyModel::joint_template()
// and joint_shapedirs()) and the model's parents; J >= 22. Throws mdvae::Error if the
// shapes disagree or joints 0..21 are not a tree rooted at 0.
BodySkeleton MakeBodySkeleton(const torch::Tensor& joint_template,
                              const torch::Tensor& joint_shapedirs,
                              const std::vector<int64_t>& parents);

// Same, computing the joint arrays from a model file's J_regressor, v_template and
// shapedirs (J = J_regressor (v_template + S b) is linear in b).
BodySkeleton MakeBodySkeleton(const BodyModelData& data);

}  // namespace mdvae
