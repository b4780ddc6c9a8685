#include "denoise/shape_from_joints.h"

#include <algorithm>

#include "common/error.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

constexpr int64_t kBodyJoints = 22;

// Per-joint, per-coordinate noise variance (cm^2) from second differences over frames where
// the joint and both neighbours are observed: [22].
torch::Tensor NoiseVarianceFromSecondDifferences(const torch::Tensor& y_cm, const torch::Tensor& mask) {
  const int64_t n = y_cm.size(0);
  if (n < 3) return torch::zeros({kBodyJoints}, torch::kFloat64);
  const auto d2 = y_cm.slice(0, 2) - 2 * y_cm.slice(0, 1, n - 1) + y_cm.slice(0, 0, n - 2);  // [N-2,22,3]
  const auto ok = (mask.slice(0, 2) & mask.slice(0, 1, n - 1) & mask.slice(0, 0, n - 2)).to(torch::kFloat64);
  const auto sum = (d2.square().mean(-1) * ok).sum(0);
  return sum / ok.sum(0).clamp_min(1.0) / 6.0;
}

}  // namespace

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
  const auto y = joints.to(torch::kFloat64) * 100.0;  // cm
  const auto m = mask.to(torch::kBool);
  const auto noise = options.debias_noise ? NoiseVarianceFromSecondDifferences(y, m)
                                          : torch::zeros({kBodyJoints}, f64);

  // Observed squared length of each bone j (joint j to its parent), j = 1..21.
  const auto& parents = body.parents();
  std::vector<int64_t> child, parent;
  std::vector<double> target;
  for (int64_t j = 1; j < kBodyJoints; ++j) {
    const int64_t p = parents[j];
    if (p < 0 || p >= kBodyJoints) continue;
    const auto both = m.select(1, j) & m.select(1, p);
    if (!both.any().item<bool>()) continue;
    const auto sq = (y.select(1, j) - y.select(1, p)).square().sum(-1).index({both});
    const double median_sq = sq.median().item<double>();
    const double share = 3.0 * (noise[j].item<double>() + noise[p].item<double>());
    // Never shrink below a quarter of the raw squared length (half the length): a floor
    // for clips whose motion, not noise, dominates the second differences.
    const double l2 = std::max(median_sq - share, 0.25 * median_sq);
    child.push_back(j);
    parent.push_back(p);
    target.push_back(std::sqrt(l2));
  }
  auto beta = torch::zeros({K}, f64);
  if (child.empty()) return beta;
  const auto ci = torch::tensor(child, torch::kInt64), pi = torch::tensor(parent, torch::kInt64);
  const auto L = torch::tensor(target, f64);                                   // [Bn] cm
  const auto rest0 = body.joint_template().to(torch::kFloat64) * 100.0;         // [J,3] cm
  const auto dirs = body.joint_shapedirs().to(torch::kFloat64) * 100.0;         // [J,3,K] cm per unit
  const auto b0 = rest0.index_select(0, ci) - rest0.index_select(0, pi);        // [Bn,3]
  const auto S = dirs.index_select(0, ci) - dirs.index_select(0, pi);           // [Bn,3,K]
  const auto eye = torch::eye(K, f64);
  for (int it = 0; it < options.iterations; ++it) {
    const auto bone = b0 + torch::matmul(S, beta);                              // [Bn,3]
    const auto len = bone.norm(2, -1).clamp_min(1e-6);
    const auto r = len - L;                                                     // [Bn]
    const auto J = torch::matmul((bone / len.unsqueeze(-1)).unsqueeze(1), S).squeeze(1);  // [Bn,K]
    const auto A = torch::matmul(J.t(), J) + options.prior_weight * eye;
    const auto g = torch::matmul(J.t(), r) + options.prior_weight * beta;
    const auto step = torch::linalg_solve(A, -g);
    beta = beta + step;
    if (step.abs().max().item<double>() < 1e-6) break;
  }
  return beta;
}

}  // namespace mdvae
