#include "denoise/state_joints.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "smpl/body_joint_kernels.h"
#include "kernels/state_joints.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

constexpr int64_t kStateJoints = StateLayout::kNumJoints;  // 22

// The differentiable path: Gram-Schmidt and BodyModel::ForwardRotations as torch ops.
torch::Tensor StateJointsGraph(const BodyModel& body, const torch::Tensor& x, const torch::Tensor& betas) {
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

// Without autograd: per frame, Gram-Schmidt and the FK of joints 0..21 in plain loops
// (float64), the rest joints once per betas row. Same values to rounding (the graph path
// computes in the body's dtype). Returns an undefined tensor where it does not apply.
torch::Tensor StateJointsLoops(const BodyModel& body, const torch::Tensor& x, const torch::Tensor& betas) {
  const bool has_betas = betas.defined() && betas.numel() > 0;
  if (!x.device().is_cpu() || (has_betas && (!betas.device().is_cpu() || betas.dim() > 2))) return {};
  const auto flat = x.reshape({-1, StateLayout::kDim}).to(torch::kFloat64).contiguous();
  const int64_t n = flat.size(0);
  // Betas rows (in the body's dtype, as BodyModel reads them) and frames per row.
  int64_t rows = 1, k = 0;
  torch::Tensor b;
  if (has_betas) {
    b = betas.to(body.dtype()).to(torch::kFloat64).contiguous();
    if (b.dim() == 2) rows = b.size(0);
    k = b.size(-1);
    if (rows == 0 || n % rows != 0) return {};  // the graph path reports the mismatch
  }
  torch::Tensor out = torch::empty({n, 3 * kStateJoints}, torch::kFloat64);
  // Frames in chunks of 256 on the intra-op threads.
  const FrameRangeRunner run = [](int64_t count, const std::function<void(int64_t, int64_t)>& frames) {
    at::parallel_for(0, count, 256, frames);
  };
  StateJointFrames(MakeRestJointBasis(body, kStateJoints), flat.data_ptr<double>(), n,
                   has_betas ? b.data_ptr<double>() : nullptr, rows, k, out.data_ptr<double>(), run);
  auto out_shape = x.sizes().slice(0, x.dim() - 1).vec();
  out_shape.push_back(3 * kStateJoints);
  return out.view(out_shape).to(x.scalar_type());
}

}  // namespace

torch::Tensor StateJointsCm(const BodyModel& body, const torch::Tensor& x, const torch::Tensor& betas) {
  if (x.size(-1) != StateLayout::kDim) {
    throw MakeError("M_beta", "states must have ", StateLayout::kDim, " entries, got ", x.size(-1));
  }
  if (body.num_joints() < kStateJoints) {
    throw MakeError("M_beta", "body model has ", body.num_joints(), " joints, need >= ", kStateJoints);
  }
  const bool graph = torch::GradMode::is_enabled() &&
                     (x.requires_grad() || (betas.defined() && betas.requires_grad()));
  if (!graph) {
    torch::Tensor out = StateJointsLoops(body, x, betas);
    if (out.defined()) return out;
  }
  return StateJointsGraph(body, x, betas);
}

}  // namespace mdvae
