#include "bodyfit/fit_targets.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>

#include "bodyfit/body_skeleton_fk.h"

namespace mdvae {

FitOptions RealTakeFitOptions() {
  FitOptions o;
  o.shape_frames = 10;
  o.shape_alternations = 1;
  o.shape_max_iterations = 50;  // a cap only: the solve converges in 20-45 iterations
  o.warm_frame_max_iterations = 20;
  o.frame_function_tolerance = 3e-3;
  o.warm_frame_function_tolerance = 1e-3;
  return o;
}

JointFitSetup MakeJointFitSetup(const BodySkeleton& skeleton, const FitTargets& targets,
                                const FitOptions& options) {
  JointFitSetup t;
  t.skeleton = &skeleton;
  t.body_joint = targets.body_joint;
  for (double w : targets.weight) t.sqrt_weight.push_back(std::sqrt(w));
  t.huber_delta = options.huber_delta;
  t.pose_prior_sqrt = std::sqrt(options.pose_prior_weight);
  return t;
}

FrameParams RigidAlignFrame(const BodySkeleton& skeleton, const double* betas,
                            const FitTargets& targets, int frame) {
  // Joints that move rigidly with the pelvis in most poses.
  static const bool kTorso[kFitJoints] = {1, 1, 1, 1, 0, 0, 1, 0, 0, 1, 0,
                                          0, 1, 1, 1, 0, 1, 1, 0, 0, 0, 0};
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas);
  const Eigen::Matrix3Xd& target = targets.frames[frame];
  std::vector<int> use;
  for (int m = 0; m < targets.num_targets(); ++m) {
    if (kTorso[targets.body_joint[m]]) use.push_back(m);
  }
  if (use.size() < 3) {
    use.clear();
    for (int m = 0; m < targets.num_targets(); ++m) use.push_back(m);
  }
  Eigen::Vector3d src_mean = Eigen::Vector3d::Zero(), dst_mean = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (int m : use) {
    const int j = targets.body_joint[m];
    const double w = targets.weight[m];
    src_mean += w * Eigen::Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
    dst_mean += w * target.col(m);
    wsum += w;
  }
  src_mean /= wsum;
  dst_mean /= wsum;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int m : use) {
    const int j = targets.body_joint[m];
    const Eigen::Vector3d s = Eigen::Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]) - src_mean;
    cov += targets.weight[m] * (target.col(m) - dst_mean) * s.transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixU() * d * svd.matrixV().transpose();
  // Model: p_j = R (J_j - J_0) + J_0 + trans; want p = R J + (dst_mean - R src_mean).
  const Eigen::Vector3d j0(rest[0], rest[1], rest[2]);
  const Eigen::Vector3d trans = dst_mean - R * src_mean + R * j0 - j0;
  FrameParams p{};
  const Eigen::AngleAxisd aa(R);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  for (int k = 0; k < 3; ++k) {
    p[k] = std::isfinite(v[k]) ? v[k] : 0.0;
    p[kPoseParams + k] = trans[k];
  }
  return p;
}

std::array<double, kFitJoints * 3> FrameJoints(const BodySkeleton& skeleton, const double* betas,
                                               const FrameParams& params) {
  std::array<double, kFitJoints * 3> joints{};
  BodySkeletonForward(skeleton, betas, params.data(), params.data() + kPoseParams, joints.data());
  return joints;
}

}  // namespace mdvae
