#include "denoise/analytic_clip_states.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "denoise/analytic_joint_ik.h"
#include "motion/gap_fill.h"
#include "motion/gaussian_kernel.h"
#include "motion/motion_state.h"
#include "kernels/state_units.h"
#include "smpl/body_joint_kernels.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

constexpr int64_t kIkJoints = 22;

// FitJointsIk's checks and messages.
void CheckClipIkInput(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights) {
  if (joints.dim() != 3 || joints.size(1) != kIkJoints || joints.size(2) != 3 || joints.size(0) == 0) {
    throw MakeError("joint IK", "joints must be [N,22,3] with N >= 1, got ", joints.sizes());
  }
  if (weights.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("joint IK", "mask must be [N,22], got ", weights.sizes());
  }
  if (body.num_joints() < kIkJoints) {
    throw MakeError("joint IK", "body model has ", body.num_joints(), " joints, need >= 22");
  }
}

// The IK's weights as FitJointsIk sees them (converted to the body's dtype), float64.
std::vector<double> IkWeights(const BodyModel& body, const torch::Tensor& weights) {
  const int64_t count = weights.numel();
  std::vector<double> w(static_cast<size_t>(count));
  if (weights.scalar_type() == torch::kBool) {
    const torch::Tensor b = weights.contiguous();
    const bool* p = b.data_ptr<bool>();
    for (int64_t i = 0; i < count; ++i) w[i] = p[i] ? 1.0 : 0.0;
  } else {
    const torch::Tensor d = weights.to(body.dtype()).to(torch::kFloat64).contiguous();
    std::copy_n(d.data_ptr<double>(), count, w.begin());
  }
  return w;
}

std::vector<double> Float64Values(const torch::Tensor& t) {
  const torch::Tensor d = t.to(torch::kFloat64).contiguous();
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

// x as the body's dtype holds it.
double InBodyDtype(bool to_float, double x) { return to_float ? static_cast<double>(static_cast<float>(x)) : x; }

// Gaussian smoothing of every column of values [n, C] (GaussianSmoothFrames' sums in its order).
std::vector<double> SmoothColumns(const std::vector<double>& values, int64_t n, int64_t C, double sigma) {
  std::vector<double> out(values.size());
  GaussianSmoothRows(values.data(), n, C, sigma, kDefaultGaussianTruncate, out.data());
  return out;
}

}  // namespace

torch::Tensor AnalyticIkStates(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights,
                               const torch::Tensor& betas) {
  CheckClipIkInput(body, joints, weights);
  const int64_t n = joints.size(0);
  const bool to_float = body.dtype() == torch::kFloat32;
  const RestJointBasis basis = MakeRestJointBasis(body, kIkJoints);
  const std::vector<double> rest = RestJointsAt(basis, betas);
  // FitJointsIk hands the IK (joints in the body's dtype * 100) / 100.
  std::vector<double> y = Float64Values(joints);
  for (double& v : y) {
    if (to_float) {
      float f = static_cast<float>(v);
      f = f * 100.0f;
      f = f / 100.0f;
      v = f;
    } else {
      v = v * 100.0 / 100.0;
    }
  }
  const std::vector<double> w = IkWeights(body, weights);
  std::vector<double> rot(static_cast<size_t>(n * kIkJoints * 9)), trans(static_cast<size_t>(n * 3)),
      pos(static_cast<size_t>(n * kIkJoints * 3));
  AnalyticJointIkFrames(basis.parents, rest.data(), y.data(), w.data(), n, false, rot.data(), trans.data(),
                        pos.data(), IntraOpFrameRunner());
  torch::Tensor states = torch::empty({n, StateLayout::kDim}, torch::kFloat32);
  float* x = states.data_ptr<float>();
  for (int64_t f = 0; f < n; ++f, x += StateLayout::kDim) {
    for (int d = 0; d < 3; ++d) x[StateLayout::kTrans.offset + d] = static_cast<float>(trans[3 * f + d] * kStateUnitsPerMetre);
    for (int64_t j = 0; j < kIkJoints; ++j) {
      const double* R = rot.data() + 9 * (f * kIkJoints + j);
      float* r6 = x + (j == 0 ? StateLayout::kRootOrient.offset : StateLayout::kPoseBody.offset + 6 * (j - 1));
      for (int i = 0; i < 3; ++i) {
        r6[i] = static_cast<float>(R[3 * i] * kRotationScale);
        r6[3 + i] = static_cast<float>(R[3 * i + 1] * kRotationScale);
      }
      for (int d = 0; d < 3; ++d) {
        x[StateLayout::kJoints.offset + 3 * j + d] =
            static_cast<float>(pos[3 * (f * kIkJoints + j) + d] * kStateUnitsPerMetre);
      }
    }
  }
  return states;
}

std::vector<CanonicalTransform> SmoothedRootCanonicalTransforms(const BodyModel& body, const torch::Tensor& joints,
                                                                const torch::Tensor& weights,
                                                                const torch::Tensor& betas, double sigma_frames) {
  CheckClipIkInput(body, joints, weights);
  if (!(sigma_frames > 0)) throw MakeError("GaussianSmoothJoints", "sigma_frames must be > 0, got ", sigma_frames);
  const int64_t n = joints.size(0), C = kIkJoints * 3;
  const std::vector<double> y = Float64Values(joints);
  const std::vector<double> w = IkWeights(body, weights);
  // GaussianSmoothJoints' fill: nothing to do when every joint is observed (finite, weight
  // > 0) in all frames or in none (the usual case: the clip's weights are per joint); a joint
  // observed in none is NaN there.
  std::vector<char> observed(static_cast<size_t>(n * kIkJoints));
  std::vector<int64_t> count(kIkJoints, 0);
  for (int64_t i = 0; i < n * kIkJoints; ++i) {
    observed[i] = w[i] != 0 && std::isfinite(y[3 * i]) && std::isfinite(y[3 * i + 1]) && std::isfinite(y[3 * i + 2]);
    count[i % kIkJoints] += observed[i];
  }
  std::vector<double> filled;
  if (std::all_of(count.begin(), count.end(), [&](int64_t c) { return c == 0 || c == n; })) {
    filled = y;
    for (int64_t i = 0; i < n * kIkJoints; ++i) {
      if (!observed[i]) std::fill_n(filled.begin() + 3 * i, 3, NAN);
    }
  } else {
    filled = Float64Values(InterpolateMissingJoints(joints, weights));
  }
  std::vector<double> smoothed = SmoothColumns(filled, n, C, sigma_frames);
  // Never-observed joints keep their values; then the IK's input in the body's dtype.
  const bool to_float = body.dtype() == torch::kFloat32;
  for (size_t i = 0; i < smoothed.size(); ++i) {
    smoothed[i] = InBodyDtype(to_float, std::isfinite(smoothed[i]) ? smoothed[i] : y[i]);
  }
  const RestJointBasis basis = MakeRestJointBasis(body, kIkJoints);
  const std::vector<double> rest = RestJointsAt(basis, betas);
  std::vector<double> rot(static_cast<size_t>(n * kIkJoints * 9)), trans(static_cast<size_t>(n * 3));
  AnalyticJointIkFrames(basis.parents, rest.data(), smoothed.data(), w.data(), n, true, rot.data(), trans.data(),
                        nullptr, IntraOpFrameRunner());
  torch::Tensor root = torch::empty({n, 3, 3}, torch::kFloat64), pelvis = torch::empty({n, 3}, torch::kFloat64);
  double* pr = root.data_ptr<double>();
  double* pp = pelvis.data_ptr<double>();
  for (int64_t f = 0; f < n; ++f) {
    std::copy_n(rot.data() + 9 * f * kIkJoints, 9, pr + 9 * f);
    for (int d = 0; d < 3; ++d) pp[3 * f + d] = trans[3 * f + d] + rest[d];  // the pelvis: trans + J_0(beta)
  }
  return CanonicalTransformsOfRoots(root, pelvis);
}

}  // namespace mdvae
