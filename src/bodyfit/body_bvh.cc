#include "bodyfit/body_bvh.h"

#include <Eigen/Geometry>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "bodyfit/internal/axis_angle.h"
#include "common/error.h"
#include "kernels/axis_rotation.h"
#include "kernels/joint_names.h"

namespace mdvae {
namespace {

constexpr double kDegrees = 180.0 / M_PI;
constexpr double kBodyBvhUnitsPerMetre = 100.0;  // the body BVH is in centimetres
// End Sites of the body BVH (head, wrists, feet) continue the last bone by this
// fraction of its length: for display only, no body joint sits there.
constexpr double kEndSiteFraction = 0.4;

// Body BVH coordinates (Y up) from the world (z up): the inverse of what the importer applies
// to a Y-up take (fitting/bvh_retargeter.h's UpAxisToWorld("y"), computed the same way).
Eigen::Matrix3d WorldToYUp() {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())
      .toRotationMatrix()
      .transpose();
}

void CheckMotionArrays(const MotionArrays& p, double fps) {
  const std::string where = "sequence";
  const int64_t frames = p.frames();
  if (frames < 1) throw MakeError(where, "has no frames");
  if (!(fps > 0) || !std::isfinite(fps)) throw MakeError(where, "frame rate ", fps, " is not positive");
  const auto check = [&](const std::vector<double>& v, int64_t per_frame, const char* name) {
    if (static_cast<int64_t>(v.size()) != per_frame * frames) {
      throw MakeError(where, name, " has ", v.size(), " values, ", frames, " frames need ", per_frame * frames);
    }
    for (double x : v) {
      if (!std::isfinite(x)) throw MakeError(where, name, " holds a value that is not finite");
    }
  };
  check(p.root_orient, 3, "root_orient");
  check(p.pose_body, 63, "pose_body");
  check(p.trans, 3, "trans");
}

// Joints 0..21 in depth-first pre-order (children by index), as BVH lists them.
std::vector<int> PreOrder(const std::vector<int>& parents) {
  std::vector<int> order, stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (int c = kFitJoints - 1; c > j; --c) {
      if (parents[c] == j) stack.push_back(c);
    }
  }
  return order;
}

double Unwrap(double angle, double near) {
  return angle + 2.0 * M_PI * std::round((near - angle) / (2.0 * M_PI));
}

Eigen::Matrix3d EulerRotation(const std::vector<int>& axes, const std::vector<double>& radians) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (size_t i = 0; i < axes.size(); ++i) r = r * AxisRotation(axes[i], radians[i]);
  return r;
}

// Nearest (chordal) rotation R_a1(t1) ... R_ak(tk) to `target` by exact
// coordinate-wise maximisation of trace(target^T R): for one angle with the
// others fixed, trace(M R_a(t)) = c0 + c1 cos t + c2 sin t.
std::vector<double> CoordinateEuler(const Eigen::Matrix3d& target, const std::vector<int>& axes,
                                    std::vector<double> radians) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    for (size_t i = 0; i < axes.size(); ++i) {
      Eigen::Matrix3d before = Eigen::Matrix3d::Identity(), after = Eigen::Matrix3d::Identity();
      for (size_t k = 0; k < i; ++k) before = before * AxisRotation(axes[k], radians[k]);
      for (size_t k = i + 1; k < axes.size(); ++k) after = after * AxisRotation(axes[k], radians[k]);
      const Eigen::Matrix3d m = after * target.transpose() * before;
      const Eigen::Vector3d a = Eigen::Vector3d::Unit(axes[i]);
      Eigen::Matrix3d cross;
      cross << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
      const double c1 = m.trace() - a.dot(m * a);
      const double c2 = (m * cross).trace();
      if (std::abs(c1) + std::abs(c2) > 1e-300) radians[i] = std::atan2(c2, c1);
    }
  }
  return radians;
}

}  // namespace

std::array<double, kFitBetas> FitBetasOf(const std::vector<double>& betas) {
  std::array<double, kFitBetas> out{};
  bool dropped = false;
  for (size_t i = 0; i < betas.size(); ++i) {
    if (!std::isfinite(betas[i])) throw MakeError("sequence", "betas[", i, "] is not finite");
    if (i < static_cast<size_t>(kFitBetas)) {
      out[i] = betas[i];
    } else {
      dropped = dropped || betas[i] != 0.0;
    }
  }
  LOG_IF(WARNING, dropped) << "sequence: betas beyond the first " << kFitBetas << " are ignored";
  return out;
}

BodyFramePose PoseBodyFrame(const BodySkeleton& s, const std::vector<double>& rest, const MotionArrays& a,
                            int64_t f) {
  BodyFramePose b;
  const double* ro = a.root_orient.data() + 3 * f;
  const double* pb = a.pose_body.data() + 63 * f;
  const double* tr = a.trans.data() + 3 * f;
  for (int j = 0; j < kFitJoints; ++j) {
    b.local[j] = AxisAngleMatrix(j == 0 ? ro : pb + 3 * (j - 1));
    const Eigen::Vector3d rj(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
    const int p = s.parents[j];
    if (p < 0) {
      b.global[j] = b.local[j];
      b.position[j] = rj + Eigen::Vector3d(tr[0], tr[1], tr[2]);
    } else {
      const Eigen::Vector3d rp(rest[3 * p], rest[3 * p + 1], rest[3 * p + 2]);
      b.global[j] = b.global[p] * b.local[j];
      b.position[j] = b.position[p] + b.global[p] * (rj - rp);
    }
  }
  return b;
}

std::vector<double> RotationToBvhAngles(const Eigen::Matrix3d& rotation,
                                        const std::vector<BvhChannel>& channels,
                                        const double* previous) {
  std::vector<int> axes;
  for (BvhChannel c : channels) {
    if (!IsPositionChannel(c)) axes.push_back(BvhChannelAxis(c));
  }
  const size_t k = axes.size();
  std::vector<double> prev(k, 0.0);
  if (previous != nullptr) {
    for (size_t i = 0; i < k; ++i) prev[i] = previous[i] / kDegrees;
  }
  std::vector<double> best;
  if (k == 3 && axes[0] != axes[1] && axes[1] != axes[2]) {
    // Closed form, then the other branch of the middle angle; both unwrapped.
    const Eigen::Vector3d e = rotation.eulerAngles(axes[0], axes[1], axes[2]);
    const std::vector<std::vector<double>> candidates = {
        {e[0], e[1], e[2]}, {e[0] + M_PI, M_PI - e[1], e[2] + M_PI}, {e[0] + M_PI, -e[1], e[2] + M_PI}};
    double best_distance = 0.0;
    for (auto c : candidates) {
      if ((EulerRotation(axes, c) - rotation).norm() > 1e-6) continue;
      double d = 0.0;
      for (size_t i = 0; i < 3; ++i) {
        c[i] = Unwrap(c[i], prev[i]);
        d += (c[i] - prev[i]) * (c[i] - prev[i]);
      }
      if (best.empty() || d < best_distance) {
        best = c;
        best_distance = d;
      }
    }
  }
  if (best.empty() && k > 0) {
    // Fewer (or repeated) axes: the nearest representable rotation.
    best = CoordinateEuler(rotation, axes, prev);
    for (size_t i = 0; i < k; ++i) best[i] = Unwrap(best[i], prev[i]);
  }
  for (double& a : best) a *= kDegrees;
  return best;
}

BvhClip BodyPoseToBvh(const MotionArrays& motion, double fps, const BodySkeleton& skeleton) {
  CheckMotionArrays(motion, fps);
  const std::array<double, kFitBetas> betas = FitBetasOf(motion.betas);
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas.data());
  const auto rest_joint = [&](int j) {
    return Eigen::Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
  };
  const std::vector<int> order = PreOrder(skeleton.parents);
  const auto& names = SmplJointNames();
  const Eigen::Matrix3d to_bvh = WorldToYUp();

  BvhClip clip;
  clip.frame_time = 1.0 / fps;
  std::vector<int> clip_index(kFitJoints, -1);  // body joint -> BvhClip joint
  for (int j : order) {
    BvhJoint joint;
    joint.name = names[j];
    const int p = skeleton.parents[j];
    joint.parent = p < 0 ? -1 : clip_index[p];
    // SMPL offsets live in the parent's (model, y-up) frame, as BVH OFFSETs do.
    if (p >= 0) joint.offset = kBodyBvhUnitsPerMetre * (rest_joint(j) - rest_joint(p));
    if (p < 0) {
      joint.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition};
    }
    for (auto c : {BvhChannel::kZrotation, BvhChannel::kYrotation, BvhChannel::kXrotation}) {
      joint.channels.push_back(c);
    }
    clip_index[j] = clip.num_joints();
    clip.joints.push_back(joint);
    const bool leaf = std::find(skeleton.parents.begin(), skeleton.parents.end(), j) ==
                      skeleton.parents.end();
    if (leaf && p >= 0) {
      BvhJoint end;
      end.name = names[j] + "_End";
      end.parent = clip_index[j];
      end.end_site = true;
      end.offset = kEndSiteFraction * joint.offset;
      clip.joints.push_back(end);
    }
  }

  const int64_t n = motion.frames();
  clip.frames = Eigen::MatrixXd::Zero(n, clip.num_channels());
  const std::vector<int> starts = clip.ChannelStarts();
  for (int64_t f = 0; f < n; ++f) {
    const BodyFramePose body = PoseBodyFrame(skeleton, rest, motion, f);
    for (int j : order) {
      const int col = starts[clip_index[j]];
      const bool root = skeleton.parents[j] < 0;
      const int rot_col = root ? col + 3 : col;
      if (root) {
        const Eigen::Vector3d x = kBodyBvhUnitsPerMetre * to_bvh * body.position[0];
        for (int k = 0; k < 3; ++k) clip.frames(f, col + k) = x[k];
      }
      // The root's rotation also carries the world z-up -> BVH Y-up turn.
      const Eigen::Matrix3d local = root ? Eigen::Matrix3d(to_bvh * body.local[0]) : body.local[j];
      const std::vector<BvhChannel> rotations(clip.joints[clip_index[j]].channels.end() - 3,
                                              clip.joints[clip_index[j]].channels.end());
      Eigen::Vector3d previous;
      if (f > 0) previous = clip.frames.block<1, 3>(f - 1, rot_col).transpose();
      const std::vector<double> angles =
          RotationToBvhAngles(local, rotations, f > 0 ? previous.data() : nullptr);
      for (int k = 0; k < 3; ++k) clip.frames(f, rot_col + k) = angles[k];
    }
  }
  return clip;
}

}  // namespace mdvae
