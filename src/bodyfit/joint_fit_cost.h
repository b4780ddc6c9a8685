// Ceres cost functors for fitting the body's joints to target joint positions.
// One functor per frame evaluates the whole skeleton once and writes
//  - 3 residuals per mapped joint: sqrt(w) (p_body - p_target), robustified per
//    joint with a Huber kernel inside the functor (r <- r sqrt(rho(|r|^2)) / |r|),
//    so that one forward kinematics pass serves every joint;
//  - 63 residuals sqrt(pose_prior) * axis-angle of joints 1..21 (keeps rotations
//    that move no mapped joint, e.g. wrist and head, at zero).
#pragma once

#include <ceres/jet.h>

#include <cmath>
#include <vector>

#include "bodyfit/body_skeleton.h"
#include "bodyfit/body_skeleton_fk.h"

namespace mdvae {

// What is fitted and how (the targets' joints and weights, the Huber width, the pose prior),
// shared by every frame's functor. ("Terms" names cost values only: LatentFitTerms,
// DenoiserLossTerms, DvaeLossTerms.)
struct JointFitSetup {
  const BodySkeleton* skeleton = nullptr;
  std::vector<int> body_joint;      // [M] 0..21
  std::vector<double> sqrt_weight;  // [M]
  double huber_delta = 0.05;        // metres (in weighted residual units)
  double pose_prior_sqrt = 0.003;   // per radian

  int num_targets() const { return static_cast<int>(body_joint.size()); }
  int num_residuals() const { return 3 * num_targets() + kPoseParams - 3; }
};

inline double ScalarPart(double x) { return x; }
template <typename J>
double ScalarPart(const J& x) { return x.a; }

// joints: [kFitJoints*3] world positions; target: [3*M]; frame: pose|trans.
template <typename T>
void WriteJointFitResiduals(const JointFitSetup& setup, const double* target, const T* joints,
                            const T* frame, T* residuals) {
  using std::sqrt;
  const double d = setup.huber_delta;
  const int m_count = setup.num_targets();
  for (int m = 0; m < m_count; ++m) {
    const int j = setup.body_joint[m];
    const double w = setup.sqrt_weight[m];
    T e[3];
    for (int k = 0; k < 3; ++k) e[k] = w * (joints[3 * j + k] - target[3 * m + k]);
    const T s = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    if (ScalarPart(s) > d * d) {
      // Huber: rho(s) = 2 d sqrt(s) - d^2 beyond the quadratic zone.
      const T f = sqrt((2.0 * d * sqrt(s) - d * d) / s);
      for (int k = 0; k < 3; ++k) e[k] *= f;
    }
    for (int k = 0; k < 3; ++k) residuals[3 * m + k] = e[k];
  }
  T* prior = residuals + 3 * m_count;
  for (int i = 3; i < kPoseParams; ++i) prior[i - 3] = setup.pose_prior_sqrt * frame[i];
}

// Betas fixed: rest joints precomputed (the per-frame stage).
struct PoseFrameCost {
  const JointFitSetup* setup;
  const double* target;  // [3*M], may be rewritten between solves
  const double* rest;    // [kFitJoints*3]

  template <typename T>
  bool operator()(const T* frame, T* residuals) const {
    T joints[kFitJoints * 3];
    PoseSkeletonJoints(setup->skeleton->parents, rest, frame, frame + kPoseParams, joints);
    WriteJointFitResiduals(*setup, target, joints, frame, residuals);
    return true;
  }
};

// Betas free (the shape stage).
struct ShapeFrameCost {
  const JointFitSetup* setup;
  const double* target;  // [3*M]

  template <typename T>
  bool operator()(const T* frame, const T* betas, T* residuals) const {
    T joints[kFitJoints * 3];
    BodySkeletonForward(*setup->skeleton, betas, frame, frame + kPoseParams, joints);
    WriteJointFitResiduals(*setup, target, joints, frame, residuals);
    return true;
  }
};

// sqrt(weight) * betas.
struct BetaPriorCost {
  double sqrt_weight;
  template <typename T>
  bool operator()(const T* betas, T* residuals) const {
    for (int b = 0; b < kFitBetas; ++b) residuals[b] = sqrt_weight * betas[b];
    return true;
  }
};

}  // namespace mdvae
