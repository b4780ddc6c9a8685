#include "denoise/internal/analytic_joint_ik.h"

#include <ATen/Parallel.h>

#include "common/error.h"

namespace mdvae {

AnalyticIkResult AnalyticJointIk(const std::vector<int64_t>& parents, const torch::Tensor& rest_joints,
                                 const torch::Tensor& joints, const torch::Tensor& weights, bool root_only) {
  const int64_t J = static_cast<int64_t>(parents.size());
  if (J < 1 || parents[0] != -1) throw MakeError("analytic IK", "parents must start with -1");
  for (int64_t j = 1; j < J; ++j) {
    if (parents[j] < 0 || parents[j] >= j) {
      throw MakeError("analytic IK", "joint ", j, " has parent ", parents[j], ", need 0 <= parent < ", j);
    }
  }
  if (rest_joints.dim() != 2 || rest_joints.size(0) != J || rest_joints.size(1) != 3) {
    throw MakeError("analytic IK", "rest joints must be [", J, ",3], got ", rest_joints.sizes());
  }
  if (joints.dim() != 3 || joints.size(1) != J || joints.size(2) != 3) {
    throw MakeError("analytic IK", "joints must be [N,", J, ",3], got ", joints.sizes());
  }
  if (weights.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("analytic IK", "weights must be [N,", J, "], got ", weights.sizes());
  }
  const int64_t n = joints.size(0);
  const auto rest_t = rest_joints.to(torch::kFloat64).contiguous();
  const auto y_t = joints.to(torch::kFloat64).contiguous();
  const auto w_t = weights.to(torch::kFloat64).contiguous();
  AnalyticIkResult out;
  out.rotations = torch::empty({n, J, 3, 3}, torch::kFloat64);
  out.trans = torch::empty({n, 3}, torch::kFloat64);
  AnalyticJointIkFrames(parents, rest_t.data_ptr<double>(), y_t.data_ptr<double>(), w_t.data_ptr<double>(), n,
                        root_only, out.rotations.data_ptr<double>(), out.trans.data_ptr<double>(), nullptr,
                        IntraOpFrameRunner());
  return out;
}

FrameRangeRunner IntraOpFrameRunner() {
  return [](int64_t n, const std::function<void(int64_t, int64_t)>& frames) { at::parallel_for(0, n, 64, frames); };
}

}  // namespace mdvae
