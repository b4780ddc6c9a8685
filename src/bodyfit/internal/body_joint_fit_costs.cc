#include "bodyfit/internal/body_joint_fit_costs.h"

#include <ceres/rotation.h>

#include <Eigen/Core>
#include <cmath>

#include "bodyfit/internal/axis_angle.h"
#include "common/error.h"
#include "kernels/joint_chain_fk.h"

namespace mdvae {

namespace {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Right Jacobian of exp on SO(3): I - (1 - cos a)/a^2 [w]x + (a - sin a)/a^3 [w]x^2, a = |w|;
// the series below 1e-4 rad, where the closed form loses its digits to cancellation.
Eigen::Matrix3d RightJacobian(const Eigen::Vector3d& w) {
  const double a2 = w.squaredNorm(), a = std::sqrt(a2);
  double c1, c2;
  if (a < 1e-4) {
    c1 = 0.5 - a2 / 24.0;
    c2 = 1.0 / 6.0 - a2 / 120.0;
  } else {
    c1 = (1.0 - std::cos(a)) / a2;
    c2 = (a - std::sin(a)) / (a2 * a);
  }
  const Eigen::Matrix3d k = CrossMatrix(w);
  return Eigen::Matrix3d::Identity() - c1 * k + c2 * k * k;
}

}  // namespace

BodyJointFrameCostFunction* MakeAutoDiffBodyJointFrameCost(const BodyJointFrameCost& cost) {
  auto* f = new BodyJointFrameCostFunction(new BodyJointFrameCost(cost));
  for (int b = 0; b < kFrameBlocks; ++b) f->AddParameterBlock(3);
  f->SetNumResiduals(kBodyJointFrameResiduals);
  return f;
}

BodyJointFrameAnalyticCost::BodyJointFrameAnalyticCost(const BodyJointFrameCost& cost) : cost_(cost) {
  for (int b = 0; b < kFrameBlocks; ++b) mutable_parameter_block_sizes()->push_back(3);
  set_num_residuals(kBodyJointFrameResiduals);
  descendants_.fill(0);
  const std::vector<int>& parents = *cost_.parents;
  for (int j = 1; j < kFitJoints; ++j) {
    for (int k = parents[j]; k >= 0; k = parents[k]) descendants_[k] |= 1u << j;
  }
}

void BodyJointFrameAnalyticCost::SetFrame(const BodyJointFrameCost& cost) {
  if (cost.parents != cost_.parents) throw MakeError("body joint frame cost", "SetFrame needs the same skeleton");
  cost_ = cost;
}

bool BodyJointFrameAnalyticCost::Evaluate(double const* const* blocks, double* residuals,
                                          double** jacobians) const {
  double frame[kFrameParams];
  for (int b = 0; b < kFrameBlocks; ++b) {
    for (int k = 0; k < 3; ++k) frame[3 * b + k] = blocks[b][k];
  }
  double local[kFitJoints * 9], global[kFitJoints * 9], joints[kFitJoints * 3];
  for (int j = 0; j < kFitJoints; ++j) {
    ceres::AngleAxisToRotationMatrix(frame + 3 * j, ceres::RowMajorAdapter3x3(local + 9 * j));
  }
  ChainJointPositions(*cost_.parents, kFitJoints, cost_.rest, local, frame + kPoseParams, joints, global);
  for (int j = 0; j < kFitJoints; ++j) {
    for (int k = 0; k < 3; ++k) {
      residuals[3 * j + k] = cost_.sqrt_weight[j] * (joints[3 * j + k] - cost_.target[3 * j + k]);
    }
  }
  double* prior = residuals + kBodyJointResiduals;
  for (int i = 3; i < kPoseParams; ++i) prior[i - 3] = cost_.inv_pose_sigma * (frame[i] - cost_.prior_pose[i]);
  if (jacobians == nullptr) return true;

  using Jacobian = Eigen::Map<Eigen::Matrix<double, kBodyJointFrameResiduals, 3, Eigen::RowMajor>>;
  for (int k = 0; k < kFitJoints; ++k) {
    if (jacobians[k] == nullptr) continue;
    Jacobian jac(jacobians[k]);
    jac.setZero();
    const Eigen::Map<const RowMajor3> g(global + 9 * k);
    const Eigen::Matrix3d turn = g * RightJacobian(Eigen::Vector3d(frame[3 * k], frame[3 * k + 1], frame[3 * k + 2]));
    const Eigen::Map<const Eigen::Vector3d> pk(joints + 3 * k);
    for (int j = 0; j < kFitJoints; ++j) {
      if (!(descendants_[k] >> j & 1u)) continue;
      const Eigen::Map<const Eigen::Vector3d> pj(joints + 3 * j);
      jac.block<3, 3>(3 * j, 0) = -cost_.sqrt_weight[j] * CrossMatrix(pj - pk) * turn;
    }
    if (k > 0) jac.block<3, 3>(kBodyJointResiduals + 3 * (k - 1), 0).diagonal().setConstant(cost_.inv_pose_sigma);
  }
  if (jacobians[kFitJoints] != nullptr) {
    Jacobian jac(jacobians[kFitJoints]);
    jac.setZero();
    for (int j = 0; j < kFitJoints; ++j) jac.block<3, 3>(3 * j, 0).diagonal().setConstant(cost_.sqrt_weight[j]);
  }
  return true;
}

BodyJointFrameAnalyticCost* MakeBodyJointFrameCost(const BodyJointFrameCost& cost) {
  return new BodyJointFrameAnalyticCost(cost);
}

}  // namespace mdvae
