// Which entries of a point set [N,P,3] are usable for scoring: every metric
// excludes masked ground truth (NaN) and missing predictions the same way.
#pragma once

#include <torch/torch.h>

#include <string>

namespace mdvae {

// [N,P] bool: true where all three coordinates are finite.
torch::Tensor FinitePoints(const torch::Tensor& points);

// Throws mdvae::Error("<where>: ...") unless `a` and `b` are both [N,P,3] with the
// same N and P (the messages name both shapes).
void CheckSamePointShape(const torch::Tensor& a, const torch::Tensor& b, const std::string& where);

// Joints 0..21 (the body joints every metric scores) of [N,J>=22,3] as a view; throws
// mdvae::Error("<where>: expected joints [N,J>=22,3], got <shape>") for any other shape.
torch::Tensor BodyJoints(const torch::Tensor& joints, const std::string& where);

// The mean of `values` over the entries where `valid` is true; NaN when there are none.
double MaskedMean(const torch::Tensor& values, const torch::Tensor& valid);

}  // namespace mdvae
