#include "denoise/internal/shape_from_joints.h"

#include <algorithm>

#include "common/error.h"
#include "smpl/body_joint_kernels.h"
#include "smpl/body_model.h"

namespace mdvae {

torch::Tensor FitBetasToBoneLengths(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask,
                                    const ShapeFromJointsOptions& options) {
  if (body.num_joints() < 22) {
    throw MakeError("shape from joints", "body model has ", body.num_joints(), " joints, need >= 22");
  }
  if (joints.dim() != 3 || joints.size(1) != 22 || joints.size(2) != 3 || joints.size(0) < 1 ||
      !mask.defined() || mask.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("shape from joints", "joints must be [N,22,3] with a [N,22] mask, got ", joints.sizes());
  }
  const int64_t n = joints.size(0);
  const torch::Tensor joints64 = joints.to(torch::kFloat64).contiguous();
  const torch::Tensor mask_b = mask.to(torch::kBool).contiguous();
  const std::vector<double> betas = FitBetasToBoneLengthsFrames(
      MakeRestJointBasis(body, 22), joints64.data_ptr<double>(), mask_b.data_ptr<bool>(), n, options);
  torch::Tensor out = torch::zeros({static_cast<int64_t>(betas.size())}, torch::kFloat64);
  std::copy(betas.begin(), betas.end(), out.data_ptr<double>());
  return out;
}

}  // namespace mdvae
