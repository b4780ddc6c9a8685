// The residuals of FitBodyToJoints (bodyfit/body_joint_fit.h), one functor per term, so that
// tests can hand each to ceres::GradientChecker. Every frame's parameters are 23 parameter
// blocks of 3 (the 22 joints' axis-angles, then the translation), not one of 69: the
// smoothness term then couples only one joint's 3 parameters across frames, so Ceres's
// Jacobian (and the preconditioner of its conjugate-gradient solve) keeps the problem's
// sparsity instead of 69 x 207 dense cells per frame triple.
//
//  - BodyJointFrameCost (one per frame, betas fixed; MakeBodyJointFrameCost gives its analytic
//    Jacobian, BodyJointFrameAnalyticCost; the templated functor is the reference the tests
//    differentiate with ceres::DynamicAutoDiffCostFunction):
//      66 residuals sqrt(w_fj) (p_j(theta_f, t_f) - y_fj) / joint_sigma      (data)
//      63 residuals (theta_fj - theta0_fj) / pose_sigma, j = 1..21           (plausibility)
//  - BlockSecondDifferenceCost (one per block and interior frame, analytic: it is linear):
//       3 residuals (x_{f-1} - 2 x_f + x_{f+1}) / sigma                       (smoothness)
#pragma once

#include <ceres/cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/sized_cost_function.h>

#include <array>
#include <cstdint>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/body_skeleton_fk.h"

namespace mdvae {

constexpr int kBodyJointResiduals = 3 * kFitJoints;                        // 66
constexpr int kPosePriorResiduals = kPoseParams - 3;                       // 63 (no root)
constexpr int kBodyJointFrameResiduals = kBodyJointResiduals + kPosePriorResiduals;
constexpr int kFrameBlocks = kFitJoints + 1;  // 22 rotations, then the translation

struct BodyJointFrameCost {
  const std::vector<int>* parents;  // [kFitJoints]
  const double* rest;               // [kFitJoints*3] rest joints at the fixed betas
  const double* target;             // [kFitJoints*3] world metres
  const double* sqrt_weight;        // [kFitJoints] sqrt(w_fj) / joint_sigma
  const double* prior_pose;         // [kPoseParams] theta0 (the root's entries unused)
  double inv_pose_sigma;            // 1 / pose_sigma, per radian

  // blocks[j]: joint j's axis-angle (j < 22), blocks[22]: the translation.
  template <typename T>
  bool operator()(T const* const* blocks, T* residuals) const {
    T frame[kFrameParams];
    for (int b = 0; b < kFrameBlocks; ++b) {
      for (int k = 0; k < 3; ++k) frame[3 * b + k] = blocks[b][k];
    }
    T joints[kFitJoints * 3];
    PoseSkeletonJoints(*parents, rest, frame, frame + kPoseParams, joints);
    for (int j = 0; j < kFitJoints; ++j) {
      for (int k = 0; k < 3; ++k) residuals[3 * j + k] = sqrt_weight[j] * (joints[3 * j + k] - target[3 * j + k]);
    }
    T* prior = residuals + kBodyJointResiduals;
    for (int i = 3; i < kPoseParams; ++i) prior[i - 3] = inv_pose_sigma * (frame[i] - prior_pose[i]);
    return true;
  }
};

// BodyJointFrameCost differentiated by 69-wide jets (one pass of the chain): the reference for
// the analytic Jacobian below.
using BodyJointFrameCostFunction = ceres::DynamicAutoDiffCostFunction<BodyJointFrameCost, kFrameParams>;
BodyJointFrameCostFunction* MakeAutoDiffBodyJointFrameCost(const BodyJointFrameCost& cost);

// The same residuals with their Jacobian written out. Turning joint k's axis-angle by delta turns
// everything below k about k: R_k(theta + delta) = R_k exp([J_r(theta) delta]x) (J_r the right
// Jacobian of SO(3)), so a descendant j moves by omega x (p_j - p_k), omega = G_k J_r delta:
//   d p_j / d theta_k = -[p_j - p_k]x G_k J_r(theta_k),   d p_j / d t = I.
// One evaluation is one chain plus 3x3 products per (ancestor, joint) pair; the jets cost 69
// derivative lanes through the whole chain, as much as a regression pass per clip.
class BodyJointFrameAnalyticCost : public ceres::CostFunction {
 public:
  explicit BodyJointFrameAnalyticCost(const BodyJointFrameCost& cost);
  bool Evaluate(double const* const* blocks, double* residuals, double** jacobians) const override;

  // Another frame of the same skeleton (cost.parents must be the one this was made with), so
  // that a frame-by-frame solve reuses one cost instead of building one per frame.
  void SetFrame(const BodyJointFrameCost& cost);
  // Bit j: joint j lies strictly below joint k (the data rows joint k's rotation moves).
  uint32_t descendants(int k) const { return descendants_[k]; }
  const std::vector<int>* parents() const { return cost_.parents; }

 private:
  BodyJointFrameCost cost_;
  std::array<uint32_t, kFitJoints> descendants_;  // bit j of [k]: j lies strictly below k
};

// What the fit uses: the analytic cost (owned by the caller, or by the ceres::Problem).
BodyJointFrameAnalyticCost* MakeBodyJointFrameCost(const BodyJointFrameCost& cost);

// Its Jacobians are constant (diagonal +-1/sigma), so it is written out rather than
// differentiated.
class BlockSecondDifferenceCost : public ceres::SizedCostFunction<3, 3, 3, 3> {
 public:
  explicit BlockSecondDifferenceCost(double inv_sigma) : inv_sigma_(inv_sigma) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    for (int i = 0; i < 3; ++i) residuals[i] = inv_sigma_ * (params[0][i] - 2.0 * params[1][i] + params[2][i]);
    if (jacobians == nullptr) return true;
    const double factor[3] = {1.0, -2.0, 1.0};
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      for (int i = 0; i < 9; ++i) jacobians[b][i] = i % 4 == 0 ? factor[b] * inv_sigma_ : 0.0;  // row-major 3x3
    }
    return true;
  }

 private:
  double inv_sigma_;
};

}  // namespace mdvae
