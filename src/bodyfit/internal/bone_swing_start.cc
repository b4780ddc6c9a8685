#include "bodyfit/internal/bone_swing_start.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>

#include "bodyfit/internal/axis_angle.h"
#include "common/error.h"

namespace mdvae {
namespace {

// The rotation taking the weighted bones `from` onto `to` (Kabsch, no centring: the bones
// share their joint); the shortest arc for a single bone.
Eigen::Matrix3d TurnBonesOnto(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to,
                              const std::vector<double>& w) {
  if (from.size() == 1) {
    return Eigen::Quaterniond::FromTwoVectors(from[0], to[0]).toRotationMatrix();
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) cov += w[i] * to[i] * from[i].transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace

std::vector<FrameParams> SwingBonesOntoJoints(const BodySkeleton& skeleton, const double* betas,
                                              const std::vector<double>& targets, const std::vector<double>& weights,
                                              const std::vector<FrameParams>& frames) {
  const size_t n = frames.size();
  if (targets.size() != n * kFitJoints * 3 || (!weights.empty() && weights.size() != n * kFitJoints)) {
    throw MakeError("bone swing start", targets.size(), " target coordinates and ", weights.size(), " weights for ",
                    n, " frames");
  }
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas);
  const auto rest_joint = [&](int j) { return Eigen::Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]); };
  std::vector<std::vector<int>> children(kFitJoints);
  for (int j = 1; j < kFitJoints; ++j) children[skeleton.parents[j]].push_back(j);

  std::vector<FrameParams> out = frames;
  for (size_t f = 0; f < n; ++f) {
    const auto target = [&](int j) {
      const double* y = &targets[(f * kFitJoints + j) * 3];
      return Eigen::Vector3d(y[0], y[1], y[2]);
    };
    const auto weight = [&](int j) {
      const double w = weights.empty() ? 1.0 : weights[f * kFitJoints + j];
      return target(j).allFinite() && w > 0 ? w : 0.0;
    };
    std::vector<Eigen::Matrix3d> global(kFitJoints);
    std::vector<Eigen::Vector3d> position(kFitJoints);
    for (int j = 0; j < kFitJoints; ++j) {  // parents[j] < j: parents come first
      const int p = skeleton.parents[j];
      const Eigen::Matrix3d local = AxisAngleMatrix(&frames[f][3 * j]);
      if (p < 0) {
        const Eigen::Vector3d trans(frames[f][kPoseParams], frames[f][kPoseParams + 1], frames[f][kPoseParams + 2]);
        position[j] = weight(j) > 0 ? target(j) : Eigen::Vector3d(rest_joint(0) + trans);
        global[j] = local;
      } else {
        position[j] = position[p] + global[p] * (rest_joint(j) - rest_joint(p));
        global[j] = global[p] * local;
      }
      std::vector<Eigen::Vector3d> from, to;
      std::vector<double> w;
      for (int c : children[j]) {
        const double wc = weight(c) * (p < 0 && weight(j) == 0 ? 0.0 : 1.0);
        // The target bone starts at the joint's own target where it has one: from the placed
        // joint, the errors of every bone above it would turn this one, most of all the short
        // bones of the spine and collars (on validation this start gave the written motion
        // 0.1 mm less error and 9 % less acceleration error with estimator noise).
        const Eigen::Vector3d bone = target(c) - (weight(j) > 0 ? target(j) : position[j]);
        if (!(wc > 0) || bone.norm() < 1e-9) continue;
        from.push_back(global[j] * (rest_joint(c) - rest_joint(j)));
        to.push_back(bone);
        w.push_back(wc);
      }
      if (!from.empty()) global[j] = TurnBonesOnto(from, to, w) * global[j];
      const Eigen::Matrix3d new_local = p < 0 ? global[j] : Eigen::Matrix3d(global[p].transpose() * global[j]);
      WriteAxisAngleNear(new_local, &frames[f][3 * j], &out[f][3 * j]);
    }
    for (int k = 0; k < 3; ++k) out[f][kPoseParams + k] = position[0][k] - rest[k];
  }
  return out;
}

}  // namespace mdvae
