#include "denoise/internal/analytic_clip_states.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "denoise/internal/analytic_joint_ik.h"
#include "kernels/clip_states.h"
#include "kernels/state_layout.h"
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

// [K] float64 values of a betas tensor ([K], [1,K] or undefined / empty: none).
std::vector<double> BetaValues(const torch::Tensor& betas) {
  if (!betas.defined() || betas.numel() == 0) return {};
  return Float64Values(betas.reshape({-1}));
}

}  // namespace

torch::Tensor AnalyticIkStates(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights,
                               const torch::Tensor& betas) {
  CheckClipIkInput(body, joints, weights);
  const int64_t n = joints.size(0);
  const std::vector<double> y = Float64Values(joints), w = IkWeights(body, weights), b = BetaValues(betas);
  const std::vector<float> x = AnalyticIkStateFrames(MakeRestJointBasis(body, kIkJoints), y.data(), w.data(), n,
                                                     b.data(), static_cast<int64_t>(b.size()), IntraOpFrameRunner());
  torch::Tensor states = torch::empty({n, StateLayout::kDim}, torch::kFloat32);
  std::copy(x.begin(), x.end(), states.data_ptr<float>());
  return states;
}

std::vector<CanonicalTransform> SmoothedRootCanonicalTransforms(const BodyModel& body, const torch::Tensor& joints,
                                                                const torch::Tensor& weights,
                                                                const torch::Tensor& betas, double sigma_frames) {
  CheckClipIkInput(body, joints, weights);
  const std::vector<double> y = Float64Values(joints), w = IkWeights(body, weights), b = BetaValues(betas);
  return SmoothedRootCanonicalTransformFrames(MakeRestJointBasis(body, kIkJoints), y.data(), w.data(), joints.size(0),
                                              b.data(), static_cast<int64_t>(b.size()), sigma_frames,
                                              IntraOpFrameRunner());
}

}  // namespace mdvae
