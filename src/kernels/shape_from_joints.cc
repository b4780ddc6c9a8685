#include "kernels/shape_from_joints.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"

namespace mdvae {
namespace {

constexpr int64_t kBodyJoints = 22;

// Per-joint, per-coordinate noise variance (cm^2) from second differences over frames where
// the joint and both neighbours are observed: [22]. y [N*22*3] cm, m [N*22].
std::vector<double> NoiseVarianceFromSecondDifferences(const double* y, const bool* m, int64_t n) {
  std::vector<double> out(kBodyJoints, 0.0);
  if (n < 3) return out;
  std::vector<double> count(kBodyJoints, 0.0);
  for (int64_t t = 0; t + 2 < n; ++t) {
    for (int64_t j = 0; j < kBodyJoints; ++j) {
      const int64_t i0 = t * kBodyJoints + j, i1 = i0 + kBodyJoints, i2 = i1 + kBodyJoints;
      if (!(m[i2] && m[i1] && m[i0])) continue;
      double sq = 0;
      for (int d = 0; d < 3; ++d) {
        const double d2 = y[3 * i2 + d] - 2 * y[3 * i1 + d] + y[3 * i0 + d];
        sq += d2 * d2;
      }
      out[j] += sq / 3.0;
      count[j] += 1.0;
    }
  }
  for (int64_t j = 0; j < kBodyJoints; ++j) out[j] = out[j] / std::max(count[j], 1.0) / 6.0;
  return out;
}

// The lower median (torch::median's choice for an even count).
double LowerMedian(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>((v.size() - 1) / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

// Plain loops and a KxK Eigen solve: the fit runs once per clip, where torch ops on ~20
// bones cost more in dispatch than in arithmetic.
std::vector<double> FitBetasToBoneLengthsFrames(const RestJointBasis& basis, const double* joints, const bool* mask,
                                                int64_t n, const ShapeFromJointsOptions& options) {
  if (basis.joints < kBodyJoints) {
    throw MakeError("shape from joints", "body model has ", basis.joints, " joints, need >= 22");
  }
  const int64_t K = basis.betas;
  if (K == 0) return {};
  std::vector<double> y(joints, joints + n * kBodyJoints * 3);
  for (double& v : y) v *= 100.0;  // cm
  const bool* m = mask;
  const std::vector<double> noise = options.debias_noise ? NoiseVarianceFromSecondDifferences(y.data(), m, n)
                                                         : std::vector<double>(kBodyJoints, 0.0);

  // Observed squared length of each bone j (joint j to its parent), j = 1..21.
  const auto& parents = basis.parents;
  std::vector<int64_t> child, parent;
  std::vector<double> target, sq;
  for (int64_t j = 1; j < kBodyJoints; ++j) {
    const int64_t p = parents[j];
    if (p < 0 || p >= kBodyJoints) continue;
    sq.clear();
    for (int64_t t = 0; t < n; ++t) {
      if (!(m[t * kBodyJoints + j] && m[t * kBodyJoints + p])) continue;
      const double* a = y.data() + 3 * (t * kBodyJoints + j);
      const double* b = y.data() + 3 * (t * kBodyJoints + p);
      double s = 0;
      for (int d = 0; d < 3; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
      sq.push_back(s);
    }
    if (sq.empty()) continue;
    const double median_sq = LowerMedian(sq);
    const double share = 3.0 * (noise[j] + noise[p]);
    // Never shrink below a quarter of the raw squared length (half the length): a floor
    // for clips whose motion, not noise, dominates the second differences.
    const double l2 = std::max(median_sq - share, 0.25 * median_sq);
    child.push_back(j);
    parent.push_back(p);
    target.push_back(std::sqrt(l2));
  }
  if (child.empty()) return std::vector<double>(static_cast<size_t>(K), 0.0);
  const int64_t bones = static_cast<int64_t>(child.size());
  // b0 [Bn,3] and S [Bn*3,K], cm (per unit of beta).
  Eigen::MatrixX3d b0(bones, 3);
  Eigen::MatrixXd S(3 * bones, K);
  for (int64_t i = 0; i < bones; ++i) {
    for (int d = 0; d < 3; ++d) {
      const int64_t c = 3 * child[i] + d, q = 3 * parent[i] + d;
      b0(i, d) = basis.base[c] * 100.0 - basis.base[q] * 100.0;
      for (int64_t k = 0; k < K; ++k) S(3 * i + d, k) = basis.directions[c * K + k] * 100.0 - basis.directions[q * K + k] * 100.0;
    }
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(K);
  Eigen::MatrixXd Jac(bones, K);
  Eigen::VectorXd r(bones);
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(K, K);
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::VectorXd sb = S * beta;  // [Bn*3]
    for (int64_t i = 0; i < bones; ++i) {
      const Eigen::Vector3d bone(b0(i, 0) + sb(3 * i), b0(i, 1) + sb(3 * i + 1), b0(i, 2) + sb(3 * i + 2));
      const double len = std::max(bone.norm(), 1e-6);
      r(i) = len - target[i];
      Jac.row(i) = (bone / len).transpose() * S.middleRows(3 * i, 3);
    }
    const Eigen::MatrixXd A = Jac.transpose() * Jac + options.prior_weight * eye;
    const Eigen::VectorXd g = Jac.transpose() * r + options.prior_weight * beta;
    const Eigen::VectorXd step = A.partialPivLu().solve(-g);
    beta += step;
    if (step.cwiseAbs().maxCoeff() < 1e-6) break;
  }
  return std::vector<double>(beta.data(), beta.data() + K);
}

}  // namespace mdvae
