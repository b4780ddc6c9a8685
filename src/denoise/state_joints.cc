#include "denoise/state_joints.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "kernels/rotation_kernels.h"
#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "smpl/body_joint_kernels.h"
#include "kernels/joint_chain_fk.h"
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
  if (k > body.num_betas()) k = body.num_betas();
  const RestJointBasis basis = MakeRestJointBasis(body, kStateJoints);
  std::vector<double> rest(static_cast<size_t>(rows * kStateJoints * 3));
  for (int64_t r = 0; r < rows; ++r) {
    const double* br = has_betas ? b.data_ptr<double>() + r * b.size(-1) : nullptr;
    RestJointsAt(basis, br, k, rest.data() + r * kStateJoints * 3);
  }
  const int64_t per_row = n / rows;
  torch::Tensor out = torch::empty({n, 3 * kStateJoints}, torch::kFloat64);
  const double* px = flat.data_ptr<double>();
  double* po = out.data_ptr<double>();
  at::parallel_for(0, n, 256, [&](int64_t begin, int64_t end) {
    double rot[kStateJoints * 9], global[kStateJoints * 9], r6[6], trans[3];
    for (int64_t f = begin; f < end; ++f) {
      const double* s = px + f * StateLayout::kDim;
      for (int64_t j = 0; j < kStateJoints; ++j) {
        const double* src = s + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
        for (int i = 0; i < 6; ++i) r6[i] = src[i] / kRotationScale;
        kernels::Rot6dToMatrix(r6, rot + 9 * j);
      }
      for (int d = 0; d < 3; ++d) trans[d] = s[StateLayout::kTrans.offset + d] / kStateUnitsPerMetre;
      double* o = po + f * 3 * kStateJoints;
      ChainJointPositions(basis.parents, kStateJoints, rest.data() + (f / per_row) * kStateJoints * 3, rot, trans, o,
                          global);
      for (int64_t i = 0; i < 3 * kStateJoints; ++i) o[i] *= kStateUnitsPerMetre;
    }
  });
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
