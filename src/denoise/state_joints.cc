#include "denoise/state_joints.h"

#include "common/error.h"
#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "smpl/body_model.h"

namespace mdvae {

torch::Tensor StateJointsCm(const BodyModel& body, const torch::Tensor& x, const torch::Tensor& betas) {
  if (x.size(-1) != StateLayout::kDim) {
    throw MakeError("M_beta", "states must have ", StateLayout::kDim, " entries, got ", x.size(-1));
  }
  const auto lead = x.sizes().slice(0, x.dim() - 1).vec();
  const auto flat = x.reshape({-1, StateLayout::kDim}).to(body.dtype());
  const int64_t n = flat.size(0);
  const auto root = Rot6dToMatrix(StateLayout::kRootOrient.Of(flat) / kRotationScale).unsqueeze(1);
  const auto pose = Rot6dToMatrix((StateLayout::kPoseBody.Of(flat) / kRotationScale).reshape({n, 21, 6}));
  const auto opts = flat.options();
  const auto rest = torch::eye(3, opts).expand({n, body.num_joints() - 22, 3, 3});
  const auto rot = torch::cat({root, pose, rest}, 1);
  torch::Tensor b;
  if (betas.defined() && betas.numel() > 0) {
    b = betas.to(body.dtype());
    if (b.dim() == 1) {
      b = b.view({1, -1}).expand({n, -1});
    } else {
      // [B,K] for x [B,...]: repeat each row over the window's frames.
      b = b.unsqueeze(1).expand({b.size(0), n / b.size(0), b.size(1)}).reshape({n, -1});
    }
    b = b.narrow(1, 0, std::min<int64_t>(b.size(1), body.num_betas()));
  }
  const auto trans = StateLayout::kTrans.Of(flat) / kStateUnitsPerMetre;
  const auto joints = body.ForwardRotations(rot, b, trans, false).joints.slice(1, 0, 22);
  auto out_shape = lead;
  out_shape.push_back(66);
  return (joints * kStateUnitsPerMetre).reshape(out_shape).to(x.scalar_type());
}

}  // namespace mdvae
