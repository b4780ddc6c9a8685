#include "bodyfit/internal/frame_levenberg_marquardt.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "bodyfit/internal/tree_block_cholesky.h"

namespace mdvae {
// Named, not anonymous: FrameLevenbergMarquardt::Workspace (external linkage) holds one.
namespace frame_lm {

constexpr int kRows = kBodyJointFrameResiduals;  // 66 data + 63 plausibility
using Hessian = Eigen::Matrix<double, kFrameParams, kFrameParams>;
using Gradient = Eigen::Matrix<double, kFrameParams, 1>;
using BlockJacobian = Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>;

// The normal equations of one frame: H = J^T J, g = J^T r, built block by block. Block k
// (joint k's rotation, k < 22, or the translation, k = 22) moves the data rows of the joints in
// moved[k]: a rotation those strictly below it, the translation every joint. The plausibility
// rows of block k (k = 1..21) depend on it alone.
class FrameNormalEquations {
 public:
  explicit FrameNormalEquations(const BodyJointFrameAnalyticCost& cost) {
    for (int k = 0; k < kFitJoints; ++k) moved_[k] = cost.descendants(k);
    moved_[kFitJoints] = (1u << kFitJoints) - 1;
    for (int b = 0; b < kFrameBlocks; ++b) jacobian_pointers_[b] = jacobians_[b].data();
    h_.setZero();
  }

  // 0.5 |r(x)|^2 of cost, and with `linearise` H and g at x.
  double Evaluate(const BodyJointFrameAnalyticCost& cost, const double* x, bool linearise) {
    std::array<const double*, kFrameBlocks> blocks;
    for (int b = 0; b < kFrameBlocks; ++b) blocks[b] = x + 3 * b;
    cost.Evaluate(blocks.data(), residuals_.data(), linearise ? jacobian_pointers_.data() : nullptr);
    double sum = 0;
    for (const double r : residuals_) sum += r * r;
    if (linearise) Linearise();
    return 0.5 * sum;
  }

  const Hessian& H() const { return h_; }
  const Gradient& g() const { return g_; }

  // J^T r with the residuals of the last Evaluate and the Jacobian of the last linearisation
  // (a chord step's gradient).
  Gradient FrozenGradient() const {
    Gradient g;
    for (int k = 0; k < kFrameBlocks; ++k) g.segment<3>(3 * k) = BlockGradient(k);
    return g;
  }

 private:
  Eigen::Vector3d BlockGradient(int k) const {
    const Eigen::Map<const Eigen::Matrix<double, kRows, 1>> r(residuals_.data());
    const BlockJacobian& jk = jacobians_[k];
    Eigen::Vector3d gk = Eigen::Vector3d::Zero();
    for (uint32_t m = moved_[k]; m; m &= m - 1) {
      const int j = __builtin_ctz(m);
      gk.noalias() += jk.block<3, 3>(3 * j, 0).transpose() * r.segment<3>(3 * j);
    }
    if (k >= 1 && k < kFitJoints) {
      const int row = kBodyJointResiduals + 3 * (k - 1);
      gk.noalias() += jk.block<3, 3>(row, 0).transpose() * r.segment<3>(row);
    }
    return gk;
  }

  void Linearise() {
    for (int k = 0; k < kFrameBlocks; ++k) {
      const BlockJacobian& jk = jacobians_[k];
      for (int l = k; l < kFrameBlocks; ++l) {
        // Blocks of unrelated joints stay the zeros they were made with (their rows are apart).
        if ((moved_[k] & moved_[l]) == 0 && l != k) continue;
        const BlockJacobian& jl = jacobians_[l];
        Eigen::Matrix3d hkl = Eigen::Matrix3d::Zero();
        for (uint32_t m = moved_[k] & moved_[l]; m; m &= m - 1) {
          const int j = __builtin_ctz(m);
          hkl.noalias() += jk.block<3, 3>(3 * j, 0).transpose() * jl.block<3, 3>(3 * j, 0);
        }
        h_.block<3, 3>(3 * k, 3 * l) = hkl;
        if (l != k) h_.block<3, 3>(3 * l, 3 * k) = hkl.transpose();
      }
      if (k >= 1 && k < kFitJoints) {
        const auto prior = jk.block<3, 3>(kBodyJointResiduals + 3 * (k - 1), 0);
        h_.block<3, 3>(3 * k, 3 * k).noalias() += prior.transpose() * prior;
      }
      g_.segment<3>(3 * k) = BlockGradient(k);
    }
  }

  std::array<uint32_t, kFrameBlocks> moved_;
  std::array<double, kRows> residuals_;
  std::array<BlockJacobian, kFrameBlocks> jacobians_;
  std::array<double*, kFrameBlocks> jacobian_pointers_;
  Hessian h_;
  Gradient g_;
};

}  // namespace frame_lm

using frame_lm::FrameNormalEquations;
using frame_lm::Gradient;

struct FrameLevenbergMarquardt::Workspace {
  explicit Workspace(const BodyJointFrameAnalyticCost& cost) : normal(cost), cholesky(*cost.parents()) {}
  FrameNormalEquations normal;
  TreeBlockCholesky cholesky;
};

FrameLevenbergMarquardt::FrameLevenbergMarquardt(const BodyJointFrameAnalyticCost& cost)
    : w_(std::make_unique<Workspace>(cost)) {}

FrameLevenbergMarquardt::~FrameLevenbergMarquardt() = default;

FrameSolveSummary FrameLevenbergMarquardt::Solve(const BodyJointFrameAnalyticCost& cost,
                                                 const FrameSolveOptions& options, double* x) {
  FrameNormalEquations& normal = w_->normal;
  TreeBlockCholesky& cholesky = w_->cholesky;
  FrameSolveSummary s;
  double current = normal.Evaluate(cost, x, options.max_iterations > 0);
  s.initial_cost = s.final_cost = current;
  if (!std::isfinite(current)) return s;
  // Damping as Ceres's LM starts it (trust-region radius 1e4, i.e. lambda 1e-4 on the scaled
  // diagonal), updated by Nielsen's rule: shrink after a good step, grow geometrically after
  // a rejected one.
  double lambda = 1e-4, growth = 2.0;
  std::array<double, kFrameParams> trial;
  while (s.iterations < options.max_iterations) {
    ++s.iterations;
    Gradient damping;
    for (int i = 0; i < kFrameParams; ++i) damping[i] = lambda * std::max(normal.H()(i, i), 1e-6);
    if (!cholesky.Factor(normal.H(), damping)) {
      lambda *= growth;
      growth *= 2;
      continue;
    }
    const Gradient step = cholesky.Solve(-normal.g());
    for (int i = 0; i < kFrameParams; ++i) trial[i] = x[i] + step[i];
    // The model's decrease -(g.d + d^T H d / 2), with (H + D) d = -g: (-g.d + d^T D d) / 2.
    const double predicted = 0.5 * (-normal.g().dot(step) + step.dot(damping.cwiseProduct(step)));
    const double cost_trial = normal.Evaluate(cost, trial.data(), false);
    if (!(std::isfinite(cost_trial) && cost_trial < current)) {
      lambda *= growth;
      growth *= 2;
      continue;
    }
    const double rho = predicted > 0 ? (current - cost_trial) / predicted : 0.0;
    const double before = current;
    std::copy(trial.begin(), trial.end(), x);
    current = cost_trial;
    lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
    growth = 2.0;
    // Chord steps (Shamanskii): the same factorisation with the gradient at the new point, taken
    // with the step's Jacobian; each costs a residual evaluation and two triangular sweeps, a
    // fifth of an iteration. Kept only while they lower the cost.
    for (int c = 0; c < options.chord_steps; ++c) {
      const Gradient chord = cholesky.Solve(-normal.FrozenGradient());
      for (int i = 0; i < kFrameParams; ++i) trial[i] = x[i] + chord[i];
      const double cost_chord = normal.Evaluate(cost, trial.data(), false);
      if (!(std::isfinite(cost_chord) && cost_chord < current)) break;
      std::copy(trial.begin(), trial.end(), x);
      current = cost_chord;
      ++s.chord_steps;
    }
    if ((before - current) / before < options.function_tolerance) break;
    // The Jacobian at the new point, unless no iteration is left to use it.
    if (s.iterations < options.max_iterations) normal.Evaluate(cost, x, true);
  }
  s.final_cost = current;
  return s;
}

}  // namespace mdvae
