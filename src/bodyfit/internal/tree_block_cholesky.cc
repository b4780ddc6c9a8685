#include "bodyfit/internal/tree_block_cholesky.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "common/error.h"

namespace mdvae {
namespace {

// The inverse of a lower-triangular 3 x 3 in closed form: Eigen's triangular solves with a
// matrix right-hand side take its general (dynamic-size) path, which dominated the factorisation.
Eigen::Matrix3d LowerInverse(const Eigen::Matrix3d& l) {
  const double a = l(0, 0), b = l(1, 0), c = l(1, 1), d = l(2, 0), e = l(2, 1), f = l(2, 2);
  Eigen::Matrix3d inv;
  inv << 1.0 / a, 0.0, 0.0,                                //
      -b / (a * c), 1.0 / c, 0.0,                          //
      (b * e - c * d) / (a * c * f), -e / (c * f), 1.0 / f;
  return inv;
}

}  // namespace

TreeBlockCholesky::TreeBlockCholesky(const std::vector<int>& parents) {
  if (parents.size() != static_cast<size_t>(kFitJoints) || parents[0] != -1) {
    throw MakeError("tree block Cholesky", "expected ", kFitJoints, " parents rooted at joint 0");
  }
  std::array<int, kFitJoints> depth{};
  for (int j = 1; j < kFitJoints; ++j) {
    int d = 0;
    for (int k = j; k > 0; k = parents[k]) {
      if (parents[k] < 0 || parents[k] >= kFitJoints || ++d > kFitJoints) {
        throw MakeError("tree block Cholesky", "joint ", j, " does not reach the root");
      }
    }
    depth[j] = d;
  }
  // Deeper joints first: every child is eliminated before its parent.
  for (int k = 0; k < kBlocks; ++k) order_[k] = k;
  std::stable_sort(order_.begin(), order_.begin() + kFitJoints, [&](int a, int b) { return depth[a] > depth[b]; });
  for (int k = 0; k < kFitJoints; ++k) {
    for (int a = parents[k]; a >= 0; a = parents[a]) later_[k].push_back(a);
    later_[k].push_back(kFitJoints);
    below_[k].resize(later_[k].size());
  }
}

bool TreeBlockCholesky::Factor(const Matrix& a, const Vector& add) {
  for (int k = 0; k < kBlocks; ++k) {
    diagonal_[k] = a.block<3, 3>(3 * k, 3 * k);
    diagonal_[k].diagonal() += add.segment<3>(3 * k);
    for (size_t i = 0; i < later_[k].size(); ++i) below_[k][i] = a.block<3, 3>(3 * later_[k][i], 3 * k);
  }
  for (const int k : order_) {
    Eigen::LLT<Eigen::Matrix3d> llt(diagonal_[k]);
    if (llt.info() != Eigen::Success) return false;
    inverse_[k] = LowerInverse(llt.matrixL());
    const std::vector<int>& later = later_[k];
    std::vector<Eigen::Matrix3d>& below = below_[k];
    for (Eigen::Matrix3d& b : below) b = (b * inverse_[k].transpose()).eval();  // L_ak = W_ak L_kk^-T
    for (size_t j = 0; j < later.size(); ++j) {  // W -= L_.k L_.k^T on k's ancestors and the translation
      const int q = later[j];
      diagonal_[q].noalias() -= below[j] * below[j].transpose();
      for (size_t i = j + 1; i < later.size(); ++i) below_[q][i - j - 1].noalias() -= below[i] * below[j].transpose();
    }
  }
  return true;
}

TreeBlockCholesky::Vector TreeBlockCholesky::Solve(const Vector& b) const {
  Vector y = b;
  for (const int k : order_) {  // L y = b
    y.segment<3>(3 * k) = (inverse_[k] * y.segment<3>(3 * k)).eval();
    for (size_t i = 0; i < later_[k].size(); ++i) y.segment<3>(3 * later_[k][i]) -= below_[k][i] * y.segment<3>(3 * k);
  }
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {  // L^T x = y
    const int k = *it;
    Eigen::Vector3d r = y.segment<3>(3 * k);
    for (size_t i = 0; i < later_[k].size(); ++i) r -= below_[k][i].transpose() * y.segment<3>(3 * later_[k][i]);
    y.segment<3>(3 * k) = inverse_[k].transpose() * r;
  }
  return y;
}

}  // namespace mdvae
