// MPJPE and V2V: mean Euclidean distance between corresponding points.
#pragma once

#include <torch/torch.h>

namespace mdvae {

// Mean ||pred - gt|| in metres over the entries of [N,P,3] where both are finite
// (masked ground truth and missing predictions are excluded); NaN when none are.
double MeanPointError(const torch::Tensor& pred, const torch::Tensor& gt);

// MPJPE in millimetres over the 22 body joints: joints [N,J>=22,3] in metres,
// only joints 0..21 are used.
double MpjpeMm(const torch::Tensor& pred_joints, const torch::Tensor& gt_joints);

// V2V in millimetres: mean vertex error of meshes [N,V,3] in metres.
double V2vMm(const torch::Tensor& pred_vertices, const torch::Tensor& gt_vertices);

}  // namespace mdvae
