#include "eval/acceleration.h"

#include "common/error.h"
#include "eval/internal/finite_points.h"

namespace mdvae {

torch::Tensor SecondDifference(const torch::Tensor& points) {
  const torch::Tensor p = points.to(torch::kFloat64);
  const int64_t n = p.size(0);
  if (n < 3) return torch::zeros({0, p.size(1), 3}, torch::kFloat64);
  return p.narrow(0, 2, n - 2) - 2.0 * p.narrow(0, 1, n - 2) + p.narrow(0, 0, n - 2);
}

static void CheckFps(double fps, const char* where) {
  if (!(fps > 0.0)) throw MakeError(where, "frame rate must be positive, got ", fps);
}

AccelerationError AccelerationErrorVsGt(const torch::Tensor& pred_joints,
                                        const torch::Tensor& gt_joints, double fps) {
  CheckFps(fps, "acceleration error");
  const torch::Tensor pred = BodyJoints(pred_joints, "acceleration error");
  const torch::Tensor gt = BodyJoints(gt_joints, "acceleration error");
  CheckSamePointShape(pred, gt, "acceleration error");
  const torch::Tensor ap = SecondDifference(pred), ag = SecondDifference(gt);
  const torch::Tensor valid = FinitePoints(ap) & FinitePoints(ag);
  const double per_frame2 = MaskedMean((ap - ag).norm(2, -1), valid);  // metres / frame^2
  return {per_frame2 * fps * fps, per_frame2 * 1000.0};
}

double MeanAccelerationMagnitude(const torch::Tensor& joints, double fps) {
  CheckFps(fps, "acceleration");
  const torch::Tensor a = SecondDifference(BodyJoints(joints, "acceleration"));
  return MaskedMean(a.norm(2, -1), FinitePoints(a)) * fps * fps;
}

}  // namespace mdvae
