#include "denoise/internal/shape_from_joints.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "denoise/denoise_test_util.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;

// Rest-pose lengths (cm) of the 21 bones among joints 0..21 for the given betas.
torch::Tensor RestBoneLengthsCm(const BodyModel& body, const torch::Tensor& betas) {
  const auto rest = body.RestJoints(betas.to(body.dtype()).unsqueeze(0))[0].to(torch::kFloat64) * 100.0;
  std::vector<torch::Tensor> out;
  for (int64_t j = 1; j < 22; ++j) out.push_back((rest[j] - rest[body.parents()[j]]).norm());
  return torch::stack(out);
}

// A performer of another shape walking: joints [N,22,3] metres.
torch::Tensor PerformerJoints(const BodyModel& body, const torch::Tensor& betas, int64_t n) {
  MotionSequence seq = SyntheticMotion(n);
  seq.betas = betas;
  return SequenceJoints(seq, body).to(torch::kFloat64);
}

// The torch implementation the plain-loop fit replaced, kept as the reference.
torch::Tensor TorchBetasToBoneLengths(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask,
                                      const ShapeFromJointsOptions& options = {}) {
  const int64_t K = body.num_betas();
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const auto y = joints.to(torch::kFloat64) * 100.0;
  const auto m = mask.to(torch::kBool);
  const int64_t n = y.size(0);
  torch::Tensor noise = torch::zeros({22}, f64);
  if (options.debias_noise && n >= 3) {
    const auto d2 = y.slice(0, 2) - 2 * y.slice(0, 1, n - 1) + y.slice(0, 0, n - 2);
    const auto ok = (m.slice(0, 2) & m.slice(0, 1, n - 1) & m.slice(0, 0, n - 2)).to(torch::kFloat64);
    noise = (d2.square().mean(-1) * ok).sum(0) / ok.sum(0).clamp_min(1.0) / 6.0;
  }
  std::vector<int64_t> child, parent;
  std::vector<double> target;
  for (int64_t j = 1; j < 22; ++j) {
    const int64_t p = body.parents()[j];
    const auto both = m.select(1, j) & m.select(1, p);
    if (!both.any().item<bool>()) continue;
    const double median_sq = (y.select(1, j) - y.select(1, p)).square().sum(-1).index({both}).median().item<double>();
    const double share = 3.0 * (noise[j].item<double>() + noise[p].item<double>());
    child.push_back(j);
    parent.push_back(p);
    target.push_back(std::sqrt(std::max(median_sq - share, 0.25 * median_sq)));
  }
  auto beta = torch::zeros({K}, f64);
  const auto ci = torch::tensor(child, torch::kInt64), pi = torch::tensor(parent, torch::kInt64);
  const auto L = torch::tensor(target, f64);
  const auto rest0 = body.joint_template().to(torch::kFloat64) * 100.0;
  const auto dirs = body.joint_shapedirs().to(torch::kFloat64) * 100.0;
  const auto b0 = rest0.index_select(0, ci) - rest0.index_select(0, pi);
  const auto S = dirs.index_select(0, ci) - dirs.index_select(0, pi);
  for (int it = 0; it < options.iterations; ++it) {
    const auto bone = b0 + torch::matmul(S, beta);
    const auto len = bone.norm(2, -1).clamp_min(1e-6);
    const auto J = torch::matmul((bone / len.unsqueeze(-1)).unsqueeze(1), S).squeeze(1);
    const auto A = torch::matmul(J.t(), J) + options.prior_weight * torch::eye(K, f64);
    const auto g = torch::matmul(J.t(), len - L) + options.prior_weight * beta;
    const auto step = torch::linalg_solve(A, -g);
    beta = beta + step;
    if (step.abs().max().item<double>() < 1e-6) break;
  }
  return beta;
}

TEST(ShapeFromJoints, MatchesTheTorchReferenceWithGapsAndOddFrameCounts) {
  const BodyModel body = TinyBody();
  torch::manual_seed(10);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64);
  for (int64_t n : {2, 31, 40}) {  // n = 2: no noise estimate; 31 / 40: odd and even medians
    const auto joints = PerformerJoints(body, truth, n) + torch::randn({n, 22, 3}, torch::kFloat64) * 0.03;
    auto mask = torch::ones({n, 22}, torch::kBool);
    mask.narrow(0, 0, n / 2).select(1, 4).fill_(false);
    mask.select(1, 20).fill_(false);
    const auto fast = FitBetasToBoneLengths(body, joints, mask);
    const auto slow = TorchBetasToBoneLengths(body, joints, mask);
    EXPECT_LT((fast - slow).abs().max().item<double>(), 1e-9) << n;
    EXPECT_GT(fast.abs().max().item<double>(), 0.05) << n;  // a real fit, not the zero start
  }
}

TEST(ShapeFromJoints, CleanJointsGiveThePerformersBoneLengths) {
  const BodyModel body = TinyBody();
  torch::manual_seed(7);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64) * 1.5;
  const auto joints = PerformerJoints(body, truth, 60);
  const auto mask = torch::ones({60, 22}, torch::kBool);
  const auto betas = FitBetasToBoneLengths(body, joints, mask);
  ASSERT_EQ(betas.size(0), body.num_betas());
  const auto err = (RestBoneLengthsCm(body, betas) - RestBoneLengthsCm(body, truth)).abs();
  const auto mean_shape_err = (RestBoneLengthsCm(body, torch::zeros_like(truth)) - RestBoneLengthsCm(body, truth)).abs();
  EXPECT_GT(mean_shape_err.max().item<double>(), 1.0);  // the case matters: > 1 cm off
  EXPECT_LT(err.max().item<double>(), 0.3);             // the fit: within 3 mm on every bone
}

TEST(ShapeFromJoints, NoisyJointsAreDebiased) {
  // 4 cm per-coordinate noise lengthens a 12 cm bone's measured length by ~30 %; the
  // second-difference estimate of the noise removes most of that bias.
  const BodyModel body = TinyBody();
  torch::manual_seed(8);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64);
  const int64_t n = 300;
  const auto clean = PerformerJoints(body, truth, n);
  const auto noisy = clean + torch::randn_like(clean) * 0.04;
  const auto mask = torch::ones({n, 22}, torch::kBool);
  const auto want = RestBoneLengthsCm(body, truth);
  ShapeFromJointsOptions raw;
  raw.debias_noise = false;
  const double err_raw = (RestBoneLengthsCm(body, FitBetasToBoneLengths(body, noisy, mask, raw)) - want).abs().mean().item<double>();
  const double err = (RestBoneLengthsCm(body, FitBetasToBoneLengths(body, noisy, mask)) - want).abs().mean().item<double>();
  EXPECT_LT(err, 0.5 * err_raw);
  EXPECT_LT(err, 1.0);  // cm, mean over bones
}

TEST(ShapeFromJoints, UnobservedJointsHaveNoTermAndBadShapesAreErrors) {
  const BodyModel body = TinyBody();
  torch::manual_seed(9);
  const auto truth = torch::randn({body.num_betas()}, torch::kFloat64);
  auto joints = PerformerJoints(body, truth, 40);
  auto mask = torch::ones({40, 22}, torch::kBool);
  const auto reference = FitBetasToBoneLengths(body, joints, mask);
  // A wild value under a 0 mask reaches no term: the other 20 bones keep their lengths (the
  // head's bone, now unobserved, follows the shape prior).
  joints.select(1, 15).fill_(1e3);
  mask.select(1, 15).fill_(false);
  const auto masked = FitBetasToBoneLengths(body, joints, mask);
  auto diff = (RestBoneLengthsCm(body, masked) - RestBoneLengthsCm(body, reference)).abs();
  diff[15 - 1] = 0.0;
  EXPECT_TRUE(torch::isfinite(masked).all().item<bool>());
  EXPECT_LT(diff.max().item<double>(), 0.3);
  EXPECT_EQ(testing::ErrorOf([&] { FitBetasToBoneLengths(body, joints.narrow(1, 0, 21), mask); }),
            "shape from joints: joints must be [N,22,3] with a [N,22] mask, got [40, 21, 3]");
}

}  // namespace
}  // namespace mdvae
