#include "motion/canonical_frame.h"

#include <cmath>

#include "common/error.h"
#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "motion/state_units.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

torch::Tensor OriginTensor(const CanonicalTransform& t, torch::Dtype dtype, double scale = 1.0) {
  return torch::tensor({t.origin[0] * scale, t.origin[1] * scale, t.origin[2] * scale},
                       torch::kFloat64)
      .to(dtype);
}

// v [...,3] -> (Rz v) [...,3] for row vectors.
torch::Tensor RotateVectors(const CanonicalTransform& t, const torch::Tensor& v) {
  return torch::matmul(v, t.Rotation(v.scalar_type()).transpose(0, 1));
}

void CheckLast3(const torch::Tensor& v, const char* name) {
  if (!v.defined() || v.dim() < 1 || v.size(-1) != 3) {
    throw MakeError("canonical frame", "'", name, "' must end in 3");
  }
}

}  // namespace

CanonicalTransform CanonicalTransform::Inverse() const {
  // p = Rz(-yaw) (p' + Rz(yaw) o) = Rz(-yaw) (p' - o') with o' = -Rz(yaw) o.
  const double c = std::cos(yaw), s = std::sin(yaw);
  CanonicalTransform inv;
  inv.yaw = -yaw;
  inv.origin = {-(c * origin[0] - s * origin[1]), -(s * origin[0] + c * origin[1]), -origin[2]};
  return inv;
}

torch::Tensor CanonicalTransform::Rotation(torch::Dtype dtype) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return torch::tensor({c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0}, torch::kFloat64)
      .reshape({3, 3})
      .to(dtype);
}

CanonicalTransform CanonicalTransformFromFrame(const torch::Tensor& root_rotation,
                                               const torch::Tensor& pelvis) {
  if (!root_rotation.defined() || root_rotation.sizes() != torch::IntArrayRef({3, 3})) {
    throw MakeError("canonical frame", "root rotation must be [3,3]");
  }
  if (!pelvis.defined() || pelvis.numel() != 3) throw MakeError("canonical frame", "pelvis must be [3]");
  const torch::Tensor R = root_rotation.to(torch::kFloat64).cpu();
  const torch::Tensor p = pelvis.to(torch::kFloat64).cpu().reshape({3});
  const double fx = R[0][2].item<double>(), fy = R[1][2].item<double>();
  CanonicalTransform t;
  if (std::hypot(fx, fy) > 1e-6) {
    t.yaw = kHalfPi - std::atan2(fy, fx);  // forward -> +y
  } else {
    const double rx = -R[0][0].item<double>(), ry = -R[1][0].item<double>();
    t.yaw = -std::atan2(ry, rx);  // right -> +x
  }
  t.origin = {p[0].item<double>(), p[1].item<double>(), 0.0};
  return t;
}

torch::Tensor TransformPoints(const CanonicalTransform& t, const torch::Tensor& points) {
  CheckLast3(points, "points");
  return RotateVectors(t, points - OriginTensor(t, points.scalar_type()));
}

torch::Tensor TransformRotations(const CanonicalTransform& t, const torch::Tensor& rotations) {
  return torch::matmul(t.Rotation(rotations.scalar_type()), rotations);
}

torch::Tensor TransformRootOrient(const CanonicalTransform& t, const torch::Tensor& root_orient) {
  CheckLast3(root_orient, "root_orient");
  return MatrixToAxisAngle(TransformRotations(t, AxisAngleToMatrix(root_orient)));
}

torch::Tensor TransformTrans(const CanonicalTransform& t, const torch::Tensor& trans,
                             const torch::Tensor& rest_pelvis) {
  CheckLast3(trans, "trans");
  CheckLast3(rest_pelvis, "rest_pelvis");
  const torch::Tensor d = rest_pelvis.to(trans.scalar_type());
  return TransformPoints(t, trans + d) - d;
}

MotionSequence TransformSequence(const CanonicalTransform& t, const MotionSequence& seq,
                                 const torch::Tensor& rest_pelvis) {
  MotionSequence out = seq;
  out.root_orient = TransformRootOrient(t, seq.root_orient);
  out.trans = TransformTrans(t, seq.trans, rest_pelvis);
  return out;
}

torch::Tensor TransformState(const CanonicalTransform& t, const torch::Tensor& x) {
  if (!x.defined() || x.dim() < 1 || x.size(-1) != StateLayout::kDim) {
    throw MakeError("canonical frame", "state must end in ", StateLayout::kDim);
  }
  const auto dtype = x.scalar_type();
  const torch::Tensor origin_cm = OriginTensor(t, dtype, kStateUnitsPerMetre);
  auto lead = x.sizes().slice(0, x.dim() - 1).vec();
  auto with = [&](int64_t a, int64_t b) {
    std::vector<int64_t> s = lead;
    s.push_back(a);
    s.push_back(b);
    return s;
  };
  const torch::Tensor trans = StateLayout::kTrans.Of(x);
  const torch::Tensor joints = StateLayout::kJoints.Of(x).reshape(with(StateLayout::kNumJoints, 3));
  const torch::Tensor pelvis = joints.select(-2, 0);
  // The rotation part of the state is linear in its columns: Rz [c0 c1] = [Rz c0, Rz c1].
  const torch::Tensor root6 = StateLayout::kRootOrient.Of(x).reshape(with(2, 3));

  const torch::Tensor new_joints = RotateVectors(t, joints - origin_cm);
  const torch::Tensor new_trans = RotateVectors(t, pelvis - origin_cm) - (pelvis - trans);
  const torch::Tensor new_root6 = RotateVectors(t, root6);
  torch::Tensor out = x.clone();
  StateLayout::kTrans.Of(out).copy_(new_trans);
  StateLayout::kRootOrient.Of(out).copy_(new_root6.reshape(StateLayout::kRootOrient.Of(x).sizes()));
  StateLayout::kJoints.Of(out).copy_(new_joints.reshape(StateLayout::kJoints.Of(x).sizes()));
  return out;
}

torch::Tensor RestPelvis(const BodyModel& body_model, const torch::Tensor& betas) {
  const auto dtype = body_model.dtype();
  torch::Tensor b = betas.defined() && betas.numel() > 0
                        ? betas.reshape({-1}).to(dtype)
                        : torch::zeros({1}, torch::TensorOptions().dtype(dtype));
  if (b.size(0) > body_model.num_betas()) b = b.narrow(0, 0, body_model.num_betas());
  torch::NoGradGuard no_grad;
  return body_model.RestJoints(b.unsqueeze(0))[0][0].to(torch::kFloat64);
}

CanonicalSequence CanonicalizeSequence(const MotionSequence& seq, const torch::Tensor& rest_pelvis) {
  ValidateSequence(seq, "sequence");
  CheckLast3(rest_pelvis, "rest_pelvis");
  const torch::Tensor pelvis0 = seq.trans[0].to(torch::kFloat64) +
                                rest_pelvis.to(torch::kFloat64).reshape({-1, 3})[0];
  CanonicalSequence c;
  c.transform = CanonicalTransformFromFrame(AxisAngleToMatrix(seq.root_orient[0]), pelvis0);
  c.seq = TransformSequence(c.transform, seq, rest_pelvis);
  return c;
}

CanonicalSequence CanonicalizeSequence(const MotionSequence& seq, const BodyModel& body_model) {
  return CanonicalizeSequence(seq, RestPelvis(body_model, seq.betas));
}

CanonicalState CanonicalizeState(const torch::Tensor& x) {
  if (!x.defined() || x.dim() != 2 || x.size(-1) != StateLayout::kDim || x.size(0) == 0) {
    throw MakeError("canonical frame", "states must be [N,", StateLayout::kDim, "] with N >= 1");
  }
  const UnpackedState first = UnpackState(x[0]);
  CanonicalState c;
  c.transform = CanonicalTransformFromFrame(first.root_orient_mat, first.joints[0]);
  c.x = TransformState(c.transform, x);
  return c;
}

}  // namespace mdvae
