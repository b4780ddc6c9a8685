#include "smpl/body_joint_kernels.h"

#include <algorithm>

#include "common/error.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

// The first `count` entries of a contiguous float or double tensor as float64.
std::vector<double> Leading(const torch::Tensor& t, int64_t count) {
  const torch::Tensor c = t.contiguous();
  std::vector<double> out(static_cast<size_t>(count));
  if (c.scalar_type() == torch::kFloat32) {
    std::copy_n(c.data_ptr<float>(), count, out.begin());
  } else {
    const torch::Tensor d = c.to(torch::kFloat64).contiguous();
    std::copy_n(d.data_ptr<double>(), count, out.begin());
  }
  return out;
}

}  // namespace

RestJointBasis MakeRestJointBasis(const BodyModel& body, int64_t joints) {
  if (body.num_joints() < joints) {
    throw MakeError("body joints", "body model has ", body.num_joints(), " joints, need >= ", joints);
  }
  RestJointBasis b;
  b.joints = joints;
  b.betas = body.num_betas();
  b.parents.assign(body.parents().begin(), body.parents().begin() + joints);
  b.base = Leading(body.joint_template(), joints * 3);
  if (b.betas > 0) b.directions = Leading(body.joint_shapedirs(), joints * 3 * b.betas);
  b.round_to_float = body.dtype() == torch::kFloat32;
  return b;
}

std::vector<double> RestJointsAt(const RestJointBasis& basis, const torch::Tensor& betas) {
  std::vector<double> rest(static_cast<size_t>(basis.joints * 3));
  if (!betas.defined() || betas.numel() == 0) {
    RestJointsAt(basis, nullptr, 0, rest.data());
    return rest;
  }
  // BodyModel converts betas to its dtype first.
  torch::Tensor b = betas.reshape({-1});
  if (basis.round_to_float) b = b.to(torch::kFloat32);
  b = b.to(torch::kFloat64).contiguous();
  RestJointsAt(basis, b.data_ptr<double>(), b.numel(), rest.data());
  return rest;
}

}  // namespace mdvae
