#include "eval/procrustes.h"

#include "eval/internal/finite_points.h"

namespace mdvae {

SimilarityTransform UmeyamaAlign(const torch::Tensor& source, const torch::Tensor& target,
                                 const torch::Tensor& weights) {
  CheckSamePointShape(source, target, "Umeyama alignment");
  const auto f64 = torch::kFloat64;
  // Zero the unused points so NaNs cannot leak into the sums.
  const torch::Tensor w = (weights.to(f64) * (weights > 0).to(f64)).unsqueeze(-1);  // [N,P,1]
  const torch::Tensor x = torch::where(w > 0, source.to(f64), torch::scalar_tensor(0.0, f64));
  const torch::Tensor y = torch::where(w > 0, target.to(f64), torch::scalar_tensor(0.0, f64));
  const torch::Tensor count = (weights > 0).sum(-1);                                // [N]
  const torch::Tensor wsum = w.sum(1).clamp_min(1e-300);                           // [N,1]
  const torch::Tensor mu_x = (w * x).sum(1) / wsum, mu_y = (w * y).sum(1) / wsum;  // [N,3]
  const torch::Tensor xc = (x - mu_x.unsqueeze(1)) * (w > 0);
  const torch::Tensor yc = (y - mu_y.unsqueeze(1)) * (w > 0);
  const torch::Tensor var_x = (w * xc.pow(2)).sum({1, 2}) / wsum.squeeze(-1);      // [N]
  // Cross-covariance Sigma = sum w (y - mu_y)(x - mu_x)^T / sum w.
  const torch::Tensor sigma =
      torch::matmul((w * yc).transpose(1, 2), xc) / wsum.unsqueeze(-1);            // [N,3,3]
  auto [u, d, vh] = torch::linalg::svd(sigma, /*full_matrices=*/false, c10::nullopt);
  // Flip the last singular direction when U V^T would be a reflection.
  const torch::Tensor sign = torch::sign(torch::det(u) * torch::det(vh));
  torch::Tensor s_diag = torch::ones({sigma.size(0), 3}, f64);
  s_diag.select(1, 2).copy_(torch::where(sign < 0, -torch::ones_like(sign), torch::ones_like(sign)));
  SimilarityTransform out;
  out.valid = (count >= 3) & (var_x > 1e-18);
  const torch::Tensor rot = torch::matmul(u * s_diag.unsqueeze(1), vh);
  const torch::Tensor scale = (d * s_diag).sum(-1) / var_x.clamp_min(1e-300);
  const torch::Tensor eye = torch::eye(3, f64).expand_as(rot);
  out.rotation = torch::where(out.valid.view({-1, 1, 1}), rot, eye);
  out.scale = torch::where(out.valid, scale, torch::ones_like(scale));
  out.translation = torch::where(
      out.valid.unsqueeze(-1),
      mu_y - out.scale.unsqueeze(-1) * torch::matmul(out.rotation, mu_x.unsqueeze(-1)).squeeze(-1),
      torch::zeros_like(mu_y));
  return out;
}

torch::Tensor ApplySimilarity(const SimilarityTransform& s, const torch::Tensor& points) {
  const torch::Tensor p = points.to(torch::kFloat64);
  return s.scale.view({-1, 1, 1}) * torch::matmul(p, s.rotation.transpose(1, 2)) +
         s.translation.unsqueeze(1);
}

double PaMpjpeMm(const torch::Tensor& pred_joints, const torch::Tensor& gt_joints) {
  const torch::Tensor pred = BodyJoints(pred_joints, "PA-MPJPE").to(torch::kFloat64);
  const torch::Tensor gt = BodyJoints(gt_joints, "PA-MPJPE").to(torch::kFloat64);
  CheckSamePointShape(pred, gt, "PA-MPJPE");
  const torch::Tensor valid = FinitePoints(pred) & FinitePoints(gt);
  const SimilarityTransform s = UmeyamaAlign(pred, gt, valid);
  const torch::Tensor aligned = ApplySimilarity(s, torch::nan_to_num(pred, 0.0, 0.0, 0.0));
  const torch::Tensor dist = (aligned - gt).norm(2, -1);
  return 1000.0 * MaskedMean(dist, valid & s.valid.unsqueeze(-1));
}

}  // namespace mdvae
