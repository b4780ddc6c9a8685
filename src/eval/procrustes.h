// Per-frame similarity (Procrustes with scale) alignment by Umeyama's method, and
// PA-MPJPE: the joint error left after aligning each predicted frame to its ground truth.
#pragma once

#include <torch/torch.h>

namespace mdvae {

// y ~ scale * R x + t per batch element.
struct SimilarityTransform {
  torch::Tensor scale;        // [N]
  torch::Tensor rotation;     // [N,3,3], det = +1
  torch::Tensor translation;  // [N,3]
  torch::Tensor valid;        // [N] bool: false where the fit was impossible (see below)
};

// Least-squares similarity from source [N,P,3] to target [N,P,3] using only the
// points where `weights` [N,P] (0/1 or any non-negative) is positive (Umeyama 1991,
// reflections excluded). A frame with fewer than 3 weighted points, or whose
// weighted source points coincide, is marked invalid (identity returned). float64.
SimilarityTransform UmeyamaAlign(const torch::Tensor& source, const torch::Tensor& target,
                                 const torch::Tensor& weights);

// scale * R p + t for points [N,P,3].
torch::Tensor ApplySimilarity(const SimilarityTransform& s, const torch::Tensor& points);

// PA-MPJPE in millimetres over joints 0..21 of [N,J>=22,3] (metres): each frame of
// the prediction is aligned to the ground truth on the joints where both are finite,
// then the mean error over those joints and all valid frames is returned; NaN when
// no frame has 3 usable joints.
double PaMpjpeMm(const torch::Tensor& pred_joints, const torch::Tensor& gt_joints);

}  // namespace mdvae
