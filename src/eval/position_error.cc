#include "eval/position_error.h"

#include "eval/internal/finite_points.h"

namespace mdvae {

double MeanPointError(const torch::Tensor& pred, const torch::Tensor& gt) {
  CheckSamePointShape(pred, gt, "point error");
  const torch::Tensor p = pred.to(torch::kFloat64), g = gt.to(torch::kFloat64);
  const torch::Tensor valid = FinitePoints(p) & FinitePoints(g);
  const torch::Tensor dist = (p - g).norm(2, -1);
  return MaskedMean(dist, valid);
}

double MpjpeMm(const torch::Tensor& pred_joints, const torch::Tensor& gt_joints) {
  return 1000.0 * MeanPointError(BodyJoints(pred_joints, "MPJPE"), BodyJoints(gt_joints, "MPJPE"));
}

double V2vMm(const torch::Tensor& pred_vertices, const torch::Tensor& gt_vertices) {
  return 1000.0 * MeanPointError(pred_vertices, gt_vertices);
}

}  // namespace mdvae
