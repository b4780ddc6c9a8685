#include "kernels/analytic_joint_ik.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <functional>


namespace mdvae {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// The pelvis' children and spine1 in SMPL order fix the root: they are the bones that move
// rigidly with it.
constexpr int64_t kRootSetSize = 4;  // joints 0..3: pelvis, left hip, right hip, spine1

// Rotation R minimising sum w |R a_i - b_i|^2 (proper, det +1), with the points centred on
// their weighted means when `centred` (then *a_mean, *b_mean are the means).
Matrix3d Kabsch(const std::vector<Vector3d>& a, const std::vector<Vector3d>& b,
                const std::vector<double>& w, bool centred, Vector3d* a_mean, Vector3d* b_mean) {
  Vector3d ma = Vector3d::Zero(), mb = Vector3d::Zero();
  if (centred) {
    double total = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
      ma += w[i] * a[i];
      mb += w[i] * b[i];
      total += w[i];
    }
    ma /= total;
    mb /= total;
  }
  Matrix3d h = Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) h += w[i] * (a[i] - ma) * (b[i] - mb).transpose();
  Eigen::JacobiSVD<Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Matrix3d u = svd.matrixU(), v = svd.matrixV();
  Matrix3d fix = Matrix3d::Identity();
  fix(2, 2) = (v * u.transpose()).determinant() < 0 ? -1.0 : 1.0;
  if (a_mean) *a_mean = ma;
  if (b_mean) *b_mean = mb;
  return v * fix * u.transpose();
}

// The minimal rotation taking direction a onto direction b (identity when either is ~0).
Matrix3d Swing(const Vector3d& a, const Vector3d& b) {
  if (a.norm() < 1e-12 || b.norm() < 1e-12) return Matrix3d::Identity();
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

struct Tree {
  std::vector<int64_t> parents;
  std::vector<std::vector<int64_t>> children;
};

Tree MakeTree(const std::vector<int64_t>& parents) {
  const int64_t J = static_cast<int64_t>(parents.size());
  Tree tree{parents, std::vector<std::vector<int64_t>>(J)};
  for (int64_t j = 1; j < J; ++j) tree.children[parents[j]].push_back(j);
  return tree;
}

// Per-thread buffers reused frame after frame (a frame is too small to pay for allocations).
struct FrameScratch {
  explicit FrameScratch(int64_t J) : y(J), w(J), local(J), global(J), pos(J) {}
  std::vector<Vector3d> y;
  std::vector<double> w;
  std::vector<Matrix3d> local, global;
  std::vector<Vector3d> pos;
  std::vector<Vector3d> a, b;
  std::vector<double> wk;
};

// One frame: s.y [J] observed joints, s.w [J] weights (0 where missing or non-finite).
void SolveFrame(const Tree& tree, const std::vector<Vector3d>& rest, bool root_only, FrameScratch& s,
                double* rot_out, double* trans_out, double* pos_out) {
  const int64_t J = static_cast<int64_t>(rest.size());
  const std::vector<Vector3d>& y = s.y;
  const std::vector<double>& w = s.w;
  std::vector<Matrix3d>& local = s.local;
  std::vector<Matrix3d>& global = s.global;
  std::vector<Vector3d>& pos = s.pos;
  std::vector<Vector3d>& a = s.a;
  std::vector<Vector3d>& b = s.b;
  std::vector<double>& wk = s.wk;
  for (auto& m : local) m.setIdentity();

  // Root: rigid fit of the root set, or of the whole observed body, or identity.
  auto collect = [&](int64_t count) {
    a.clear(), b.clear(), wk.clear();
    for (int64_t j = 0; j < count; ++j) {
      if (w[j] <= 0) continue;
      a.push_back(rest[j]);
      b.push_back(y[j]);
      wk.push_back(w[j]);
    }
  };
  collect(std::min<int64_t>(kRootSetSize, J));
  if (a.size() < 3) collect(J);
  Vector3d a_mean = rest[0], b_mean = rest[0];
  if (a.size() >= 3) {
    local[0] = Kabsch(a, b, wk, true, &a_mean, &b_mean);
  } else if (!a.empty()) {
    Kabsch(a, b, wk, true, &a_mean, &b_mean);  // means only; rotation undetermined
  }
  global[0] = local[0];
  pos[0] = w[0] > 0 ? y[0] : Vector3d(b_mean + local[0] * (rest[0] - a_mean));

  for (int64_t j = 0; j < J; ++j) {
    if (j > 0 && !root_only) {
      const int64_t p = tree.parents[j];
      pos[j] = pos[p] + global[p] * (rest[j] - rest[p]);
      // Children's targets in the parent's posed frame, from this joint's FK position.
      a.clear(), b.clear(), wk.clear();
      for (int64_t c : tree.children[j]) {
        if (w[c] <= 0) continue;
        a.push_back(rest[c] - rest[j]);
        b.push_back(global[p].transpose() * (y[c] - pos[j]));
        wk.push_back(w[c]);
      }
      if (a.size() == 1) local[j] = Swing(a[0], b[0]);
      if (a.size() >= 2) local[j] = Kabsch(a, b, wk, false, nullptr, nullptr);
      global[j] = global[p] * local[j];
    }
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) rot_out[9 * j + 3 * r + c] = local[j](r, c);
    }
    if (pos_out && (j == 0 || !root_only)) {
      for (int d = 0; d < 3; ++d) pos_out[3 * j + d] = pos[j][d];
    }
  }
  for (int d = 0; d < 3; ++d) trans_out[d] = pos[0][d] - rest[0][d];
}

void SolveFrames(const Tree& tree, const std::vector<Vector3d>& rest, const double* yp, const double* wp,
                 int64_t n, bool root_only, double* rp, double* tp, double* pp, const FrameRangeRunner& run) {
  const int64_t J = static_cast<int64_t>(rest.size());
  const std::function<void(int64_t, int64_t)> frames = [&](int64_t begin, int64_t end) {
    FrameScratch s(J);
    for (int64_t f = begin; f < end; ++f) {
      for (int64_t j = 0; j < J; ++j) {
        const double* q = yp + 3 * (f * J + j);
        s.y[j] = Vector3d(q[0], q[1], q[2]);
        s.w[j] = wp[f * J + j] > 0 && s.y[j].allFinite() ? wp[f * J + j] : 0.0;
      }
      SolveFrame(tree, rest, root_only, s, rp + 9 * J * f, tp + 3 * f, pp ? pp + 3 * J * f : nullptr);
    }
  };
  if (run) {
    run(n, frames);
  } else {
    frames(0, n);
  }
}

std::vector<Vector3d> RestVectors(const double* rest, int64_t J) {
  std::vector<Vector3d> out(J);
  for (int64_t j = 0; j < J; ++j) out[j] = Vector3d(rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]);
  return out;
}

}  // namespace

void AnalyticJointIkFrames(const std::vector<int64_t>& parents, const double* rest, const double* joints,
                           const double* weights, int64_t n, bool root_only, double* rotations, double* trans,
                           double* positions, const FrameRangeRunner& run) {
  const int64_t J = static_cast<int64_t>(parents.size());
  SolveFrames(MakeTree(parents), RestVectors(rest, J), joints, weights, n, root_only, rotations, trans, positions,
              run);
}

}  // namespace mdvae
