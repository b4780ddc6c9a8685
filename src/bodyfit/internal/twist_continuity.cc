#include "bodyfit/internal/twist_continuity.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <utility>

#include "bodyfit/internal/axis_angle.h"

namespace mdvae {
namespace {

// The split a of one (j, c) pair: j turned to Rj Rot(d, a), c to Rot(d, a)^T Rc. Nearness to the
// previous frame is the chordal one, |Rj Rot - Pj|_F^2 + |Rot^T Rc - Pc|_F^2 = 12 - 2 tr(S Rot)
// with S = Pj^T Rj + Pc Rc^T, and Rodrigues' Rot = cos a I + sin a [d]x + (1 - cos a) d d^T makes
// tr(S Rot) = d^T S d + cos a (tr S - d^T S d) + sin a tr(S [d]x): its maximum is closed-form.
struct TwistSplit {
  Eigen::Vector3d axis;            // the bone j -> c in j's frame (unit)
  Eigen::Matrix3d rj, rc;          // this frame's local rotations
  Eigen::Matrix3d prev_j, prev_c;  // the previous frame's

  // tr(S Rot(a)) = base + along_cos cos a + along_sin sin a.
  void Coefficients(double* base, double* along_cos, double* along_sin) const {
    const Eigen::Matrix3d S = prev_j.transpose() * rj + prev_c * rc.transpose();
    *base = axis.dot(S * axis);
    *along_cos = S.trace() - *base;
    *along_sin = (S * CrossMatrix(axis)).trace();
  }
  // The angle nearest the previous frame and how much nearer it is than a = 0 (chordal).
  double BestAngle(double* gain) const {
    double base, along_cos, along_sin;
    Coefficients(&base, &along_cos, &along_sin);
    const double a = std::atan2(along_sin, along_cos);
    *gain = 2 * (std::hypot(along_cos, along_sin) - along_cos);
    return a;
  }
};

}  // namespace

void ContinueTwists(const BodySkeleton& skeleton, const std::vector<double>& rest, double max_step_rad,
                    std::vector<FrameParams>* frames, TwistContinuitySummary* summary) {
  TwistContinuitySummary s;
  // The only child of each joint that has one (-1 otherwise) and the bone to it; the root's
  // rotation is the world's and has three children.
  std::vector<int> only_child(kFitJoints, -1), children(kFitJoints, 0);
  std::vector<Eigen::Vector3d> axis(kFitJoints, Eigen::Vector3d::Zero());
  for (int c = 1; c < kFitJoints; ++c) ++children[skeleton.parents[c]];
  for (int c = 1; c < kFitJoints; ++c) {
    const int j = skeleton.parents[c];
    const Eigen::Vector3d bone(rest[3 * c] - rest[3 * j], rest[3 * c + 1] - rest[3 * j + 1],
                               rest[3 * c + 2] - rest[3 * j + 2]);
    if (j > 0 && children[j] == 1 && bone.norm() > 1e-9) only_child[j] = c, axis[j] = bone.normalized();
  }
  // A step is larger than max_step_rad where tr(P^T R) < 1 + 2 cos(max_step_rad): one dot
  // product of the two matrices, each frame's converted once.
  const double min_trace = 1 + 2 * std::cos(std::min(max_step_rad, M_PI));
  std::vector<FrameParams>& f = *frames;
  std::vector<Eigen::Matrix3d> prev(kFitJoints), cur(kFitJoints);
  const auto convert = [&](size_t t, std::vector<Eigen::Matrix3d>* m) {
    for (int j = 1; j < kFitJoints; ++j) (*m)[j] = AxisAngleMatrix(&f[t][3 * j]);
  };
  const auto jumped = [&](int j) { return (prev[j].cwiseProduct(cur[j])).sum() < min_trace; };
  if (!f.empty()) convert(0, &prev);
  for (size_t t = 1; t < f.size(); ++t) {
    convert(t, &cur);
    // Greedy by gain: of the links at which a rotation jumped, re-split the one whose re-split
    // brings the frame's rotations nearest the previous frame's, then look again. (A link
    // next to a flipped one could take part of that flip on its own axis; the flipped link
    // itself undoes all of it, so it gains most and goes first.)
    for (int round = 0; round < kFitJoints; ++round) {
      int best_j = -1;
      double best_gain = 1e-9, best_a = 0;
      for (int j = 1; j < kFitJoints; ++j) {
        const int c = only_child[j];
        if (c < 0 || !(jumped(j) || jumped(c))) continue;
        const TwistSplit split{axis[j], cur[j], cur[c], prev[j], prev[c]};
        double gain = 0;
        const double a = split.BestAngle(&gain);
        if (gain > best_gain) best_gain = gain, best_j = j, best_a = a;
      }
      if (best_j < 0) break;
      const int c = only_child[best_j];
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(best_a, axis[best_j]).toRotationMatrix();
      cur[best_j] = cur[best_j] * turn;
      cur[c] = turn.transpose() * cur[c];
      WriteAxisAngleNear(cur[best_j], &f[t - 1][3 * best_j], &f[t][3 * best_j]);
      WriteAxisAngleNear(cur[c], &f[t - 1][3 * c], &f[t][3 * c]);
      ++s.resplits;
    }
    std::swap(prev, cur);
  }
  if (summary) *summary = s;
}

}  // namespace mdvae
