#include "eval/foot_skating.h"

#include <limits>

#include "common/error.h"
#include "eval/internal/finite_points.h"

namespace mdvae {

static torch::Tensor FootPoints(const torch::Tensor& joints) {
  BodyJoints(joints, "foot skating");  // the shape check
  const torch::Tensor idx = torch::tensor({kFootJoints[0], kFootJoints[1], kFootJoints[2], kFootJoints[3]},
                                          torch::kLong);
  return joints.to(torch::kFloat64).index_select(1, idx);  // [N,4,3]
}

torch::Tensor FootContacts(const torch::Tensor& joints, double fps, const FootContactOptions& options) {
  if (!(fps > 0.0)) throw MakeError("foot skating", "frame rate must be positive, got ", fps);
  const torch::Tensor feet = FootPoints(joints);
  const int64_t n = feet.size(0);
  if (n < 2) return torch::zeros({0, 4}, torch::kBool);
  const torch::Tensor finite = FinitePoints(feet);                              // [N,4]
  const torch::Tensor z = feet.select(2, 2);                                    // [N,4]
  const double inf = std::numeric_limits<double>::infinity();
  const torch::Tensor floor = torch::where(finite, z, torch::scalar_tensor(inf, torch::kFloat64))
                                  .amin(0, /*keepdim=*/true);                   // [1,4]
  const torch::Tensor low = finite & ((z - floor) <= options.height_margin);
  const torch::Tensor z0 = z.narrow(0, 0, n - 1), z1 = z.narrow(0, 1, n - 1);
  const torch::Tensor still = ((z1 - z0).abs() * fps) <= options.max_vertical_speed;
  return low.narrow(0, 0, n - 1) & low.narrow(0, 1, n - 1) & still;
}

FootSkating MeasureFootSkating(const torch::Tensor& joints, const torch::Tensor& contact_joints,
                               double fps, const FootContactOptions& options) {
  const torch::Tensor feet = FootPoints(joints);
  if (feet.size(0) != contact_joints.size(0)) {
    throw MakeError("foot skating", "frame counts differ: ", feet.size(0), " vs ",
                    contact_joints.size(0));
  }
  const torch::Tensor contact = FootContacts(contact_joints, fps, options);
  const int64_t n = feet.size(0);
  if (n < 2) return {std::numeric_limits<double>::quiet_NaN(), 0};
  const torch::Tensor step = feet.narrow(0, 1, n - 1) - feet.narrow(0, 0, n - 1);  // [N-1,4,3]
  const torch::Tensor speed = step.narrow(2, 0, 2).norm(2, -1) * fps;
  const torch::Tensor valid = contact & FinitePoints(step);
  return {MaskedMean(speed, valid), valid.sum().item<int64_t>()};
}

}  // namespace mdvae
