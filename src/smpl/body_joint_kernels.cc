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

void RestJointsAt(const RestJointBasis& basis, const double* betas, int64_t count, double* rest) {
  const int64_t k = std::min(count, basis.betas);
  for (int64_t i = 0; i < basis.joints * 3; ++i) {
    double v = basis.base[i];
    const double* d = basis.directions.data() + i * basis.betas;
    for (int64_t c = 0; c < k; ++c) v += d[c] * betas[c];
    rest[i] = basis.round_to_float ? static_cast<double>(static_cast<float>(v)) : v;
  }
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

void PosedJoints(const std::vector<int64_t>& parents, const double* rest, const double* rot, const double* trans,
                 double* out, double* global) {
  const int64_t J = static_cast<int64_t>(parents.size());
  for (int i = 0; i < 9; ++i) global[i] = rot[i];
  for (int d = 0; d < 3; ++d) out[d] = rest[d] + trans[d];
  for (int64_t j = 1; j < J; ++j) {
    const int64_t p = parents[j];
    const double* gp = global + 9 * p;
    const double* r = rot + 9 * j;
    double* g = global + 9 * j;
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) g[3 * a + c] = gp[3 * a] * r[c] + gp[3 * a + 1] * r[3 + c] + gp[3 * a + 2] * r[6 + c];
    }
    const double off[3] = {rest[3 * j] - rest[3 * p], rest[3 * j + 1] - rest[3 * p + 1], rest[3 * j + 2] - rest[3 * p + 2]};
    for (int a = 0; a < 3; ++a) {
      out[3 * j + a] = out[3 * p + a] + gp[3 * a] * off[0] + gp[3 * a + 1] * off[1] + gp[3 * a + 2] * off[2];
    }
  }
}

}  // namespace mdvae
