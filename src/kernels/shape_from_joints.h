// Body shape from observed joints alone (seed Sec. 5: "beta from the mean observed shape, or
// fitted once when only joints are observed"). A joint observation without betas used to be
// read with the mean shape, whose bone lengths differ from a real performer's: the IK floor
// alone was 24 mm on clean held-out takes, and the prior then reconstructed the IK states to
// 94 mm instead of 41 mm (`mdvae reconstruct --reconstruct_ik`, docs/denoising.md).
//
// The fit matches rest-pose bone lengths, which do not depend on the pose: for each of the 21
// bones (joint j to its parent, joints 0..21) the observed length is the median over frames of
// |y_j - y_parent|^2, minus the noise's share 3 (s_j^2 + s_parent^2), with s_j^2 each joint's
// per-coordinate noise variance estimated from second differences (white noise of variance s^2
// gives E[(y_{t+1} - 2 y_t + y_{t-1})^2] = 6 s^2; 30 Hz motion adds ~1 cm, far below 4 cm noise).
// Then Gauss-Newton on r_b(beta) = |B_b(beta)| - L_b (cm) with a ridge prior_weight * |beta|^2,
// where B_b(beta) = rest joint j - rest joint parent = linear in beta (BodyModel::RestJoints).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/rest_joints.h"

namespace mdvae {

struct ShapeFromJointsOptions {
  int iterations = 10;        // Gauss-Newton steps (converges in 3-5 on real takes)
  double prior_weight = 0.1;  // per unit^2 of beta, against residuals in cm^2
  bool debias_noise = true;   // subtract the noise's share from the squared lengths
};

// The fit on buffers (LibTorch-free): basis of the body's first 22 joints
// (kernels/rest_joints.h), joints [n*22*3] metres, mask [n*22] -> betas [basis.betas].
std::vector<double> FitBetasToBoneLengthsFrames(const RestJointBasis& basis, const double* joints, const bool* mask,
                                                int64_t n, const ShapeFromJointsOptions& options = {});

}  // namespace mdvae
