#include "motion/canonical_frame.h"

#include <cmath>

#include "common/error.h"
#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "kernels/state_units.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

void CheckLast3(const torch::Tensor& v, const char* name) {
  if (!v.defined() || v.dim() < 1 || v.size(-1) != 3) {
    throw MakeError("canonical frame", "'", name, "' must end in 3");
  }
}

// Rz(yaw_k) [W,3,3] and origin_k * scale [W,3] of each transform.
torch::Tensor RotationsOf(const std::vector<CanonicalTransform>& ts, torch::Dtype dtype) {
  std::vector<double> r;
  r.reserve(9 * ts.size());
  for (const auto& t : ts) {
    const double c = std::cos(t.yaw), s = std::sin(t.yaw);
    r.insert(r.end(), {c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0});
  }
  return torch::tensor(r, torch::kFloat64).reshape({static_cast<int64_t>(ts.size()), 3, 3}).to(dtype);
}

torch::Tensor OriginsOf(const std::vector<CanonicalTransform>& ts, torch::Dtype dtype, double scale) {
  std::vector<double> o;
  o.reserve(3 * ts.size());
  for (const auto& t : ts) o.insert(o.end(), {t.origin[0] * scale, t.origin[1] * scale, t.origin[2] * scale});
  return torch::tensor(o, torch::kFloat64).reshape({static_cast<int64_t>(ts.size()), 3}).to(dtype);
}

// v [W,...,3] -> row k rotated by R[k] (row vectors: v R^T).
torch::Tensor RotateRows(const torch::Tensor& R, const torch::Tensor& v) {
  return torch::bmm(v.reshape({v.size(0), -1, 3}), R.transpose(1, 2)).reshape(v.sizes());
}

// v [W,...,3] minus origin row k, broadcast over the middle dimensions.
torch::Tensor MinusOrigins(const torch::Tensor& v, const torch::Tensor& origins) {
  std::vector<int64_t> shape(v.dim(), 1);
  shape[0] = origins.size(0);
  shape.back() = 3;
  return v - origins.view(shape);
}

}  // namespace

torch::Tensor RotationOf(const CanonicalTransform& t, torch::Dtype dtype) { return RotationsOf({t}, dtype)[0]; }

CanonicalTransform CanonicalTransformFromFrame(const torch::Tensor& root_rotation,
                                               const torch::Tensor& pelvis) {
  if (!root_rotation.defined() || root_rotation.sizes() != torch::IntArrayRef({3, 3})) {
    throw MakeError("canonical frame", "root rotation must be [3,3]");
  }
  if (!pelvis.defined() || pelvis.numel() != 3) throw MakeError("canonical frame", "pelvis must be [3]");
  return CanonicalTransformsOfRoots(root_rotation.unsqueeze(0), pelvis.reshape({1, 3}))[0];  // one rule
}

std::vector<CanonicalTransform> CanonicalTransformsOfStates(const torch::Tensor& x) {
  if (!x.defined() || x.dim() != 2 || x.size(1) != StateLayout::kDim) {
    throw MakeError("canonical frame", "states must be [W,", StateLayout::kDim, "]");
  }
  return CanonicalTransformsOfRoots(Rot6dToMatrix(StateLayout::kRootOrient.Of(x).to(torch::kFloat64) / kRotationScale),
                                    StateLayout::kJoints.Of(x).narrow(-1, 0, 3).to(torch::kFloat64) /
                                        kStateUnitsPerMetre);
}

std::vector<CanonicalTransform> CanonicalTransformsOfRoots(const torch::Tensor& root_rotations,
                                                           const torch::Tensor& pelvis_positions) {
  if (!root_rotations.defined() || root_rotations.dim() != 3 || root_rotations.size(1) != 3 ||
      root_rotations.size(2) != 3 || !pelvis_positions.defined() ||
      pelvis_positions.sizes() != torch::IntArrayRef({root_rotations.size(0), 3})) {
    throw MakeError("canonical frame", "root rotations must be [W,3,3] and pelvis positions [W,3]");
  }
  const torch::Tensor R = root_rotations.to(torch::kFloat64).contiguous();
  const torch::Tensor pelvis = pelvis_positions.to(torch::kFloat64).contiguous();
  const auto r = R.accessor<double, 3>();
  const auto p = pelvis.accessor<double, 2>();
  std::vector<CanonicalTransform> out;
  out.reserve(R.size(0));
  for (int64_t k = 0; k < R.size(0); ++k) {
    out.push_back(CanonicalTransformFromAxes(r[k][0][2], r[k][1][2], r[k][0][0], r[k][1][0], p[k][0], p[k][1]));
  }
  return out;
}

std::vector<CanonicalTransform> InverseTransforms(const std::vector<CanonicalTransform>& t) {
  std::vector<CanonicalTransform> out;
  out.reserve(t.size());
  for (const auto& x : t) out.push_back(x.Inverse());
  return out;
}

torch::Tensor TransformPoints(const CanonicalTransform& t, const torch::Tensor& points) {
  CheckLast3(points, "points");
  return TransformPointSets({t}, points.unsqueeze(0)).squeeze(0);
}

torch::Tensor TransformRotations(const CanonicalTransform& t, const torch::Tensor& rotations) {
  return torch::matmul(RotationOf(t, rotations.scalar_type()), rotations);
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
  return TransformStates({t}, x.unsqueeze(0)).squeeze(0);
}

torch::Tensor TransformPointSets(const std::vector<CanonicalTransform>& t, const torch::Tensor& points) {
  CheckLast3(points, "points");
  if (points.dim() < 2 || points.size(0) != static_cast<int64_t>(t.size())) {
    throw MakeError("canonical frame", "points must be [W,...,3] with one transform per row");
  }
  const auto dtype = points.scalar_type();
  return RotateRows(RotationsOf(t, dtype), MinusOrigins(points, OriginsOf(t, dtype, 1.0)));
}

torch::Tensor TransformStates(const std::vector<CanonicalTransform>& t, const torch::Tensor& x) {
  if (!x.defined() || x.dim() < 2 || x.size(-1) != StateLayout::kDim ||
      x.size(0) != static_cast<int64_t>(t.size())) {
    throw MakeError("canonical frame", "states must be [W,...,", StateLayout::kDim, "] with one transform per row");
  }
  const auto dtype = x.scalar_type();
  const torch::Tensor R = RotationsOf(t, dtype), origin_cm = OriginsOf(t, dtype, kStateUnitsPerMetre);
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

  const torch::Tensor new_joints = RotateRows(R, MinusOrigins(joints, origin_cm));
  const torch::Tensor new_trans = RotateRows(R, MinusOrigins(pelvis, origin_cm)) - (pelvis - trans);
  const torch::Tensor new_root6 = RotateRows(R, root6);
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
  CanonicalState c;
  c.transform = CanonicalTransformsOfStates(x.narrow(0, 0, 1))[0];  // the one heading rule
  c.x = TransformState(c.transform, x);
  return c;
}

}  // namespace mdvae
