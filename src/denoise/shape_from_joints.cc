#include "denoise/shape_from_joints.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "smpl/body_joint_kernels.h"
#include "smpl/body_model.h"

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
torch::Tensor FitBetasToBoneLengths(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask,
                                    const ShapeFromJointsOptions& options) {
  if (body.num_joints() < kBodyJoints) {
    throw MakeError("shape from joints", "body model has ", body.num_joints(), " joints, need >= 22");
  }
  if (joints.dim() != 3 || joints.size(1) != kBodyJoints || joints.size(2) != 3 || joints.size(0) < 1 ||
      !mask.defined() || mask.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("shape from joints", "joints must be [N,22,3] with a [N,22] mask, got ", joints.sizes());
  }
  const int64_t K = body.num_betas();
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  if (K == 0) return torch::zeros({0}, f64);
  const int64_t n = joints.size(0);
  const torch::Tensor joints64 = joints.to(torch::kFloat64).contiguous();
  const torch::Tensor mask_b = mask.to(torch::kBool).contiguous();
  std::vector<double> y(joints64.data_ptr<double>(), joints64.data_ptr<double>() + n * kBodyJoints * 3);
  for (double& v : y) v *= 100.0;  // cm
  const bool* m = mask_b.data_ptr<bool>();
  const std::vector<double> noise = options.debias_noise ? NoiseVarianceFromSecondDifferences(y.data(), m, n)
                                                         : std::vector<double>(kBodyJoints, 0.0);

  // Observed squared length of each bone j (joint j to its parent), j = 1..21.
  const auto& parents = body.parents();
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
  auto beta_t = torch::zeros({K}, f64);
  if (child.empty()) return beta_t;
  const int64_t bones = static_cast<int64_t>(child.size());
  const RestJointBasis basis = MakeRestJointBasis(body, kBodyJoints);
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
  std::copy_n(beta.data(), K, beta_t.data_ptr<double>());
  return beta_t;
}

}  // namespace mdvae
