// Cholesky factorisation of one frame's 69 x 69 normal equations (bodyfit/internal/
// frame_levenberg_marquardt.h) that follows the kinematic tree. Joint k's rotation moves only
// the joints below it and the translation moves all, so block (k, l) of J^T J is zero unless one
// of k, l is an ancestor of the other (or the translation). Eliminating children before
// parents and the translation last creates no fill outside that pattern: each block meets only
// its ancestors and the translation, which already couple to one another. The factorisation
// then costs sum_k (ancestors of k)^2 products of 3 x 3 blocks, about 11k multiply-adds for the
// SMPL tree, against 69^3 / 6 = 55k for a dense one (whose blocked code is also slow at this
// size).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "bodyfit/body_skeleton.h"

namespace mdvae {

class TreeBlockCholesky {
 public:
  using Matrix = Eigen::Matrix<double, kFrameParams, kFrameParams>;
  using Vector = Eigen::Matrix<double, kFrameParams, 1>;

  // parents: [kFitJoints], parents[0] = -1, each parent before its child (as in SMPL).
  explicit TreeBlockCholesky(const std::vector<int>& parents);

  // Factors a + diag(add) (only a's blocks on the pattern, below the diagonal, are read; add
  // is a Levenberg-Marquardt damping). false if that is not positive definite.
  bool Factor(const Matrix& a, const Vector& add);
  // x with a x = b for the last factored a.
  Vector Solve(const Vector& b) const;

 private:
  static constexpr int kBlocks = kFitJoints + 1;  // the rotations, then the translation
  // Blocks in elimination order (children first, the translation last), and for each block
  // the blocks it couples to that are eliminated after it (its ancestors, then the translation).
  std::array<int, kBlocks> order_;
  std::array<std::vector<int>, kBlocks> later_;
  // L's blocks: inverse_[k] the inverse of the lower-triangular L_kk, below_[k][i] the block
  // (later_[k][i], k); while factoring, diagonal_ and below_ hold the Schur complement's blocks. later_[q] for an ancestor q
  // of k is the tail of later_[k] after q, so block (later_[k][i], later_[k][j]), i > j, is
  // below_[later_[k][j]][i - j - 1].
  std::array<Eigen::Matrix3d, kBlocks> diagonal_;
  std::array<Eigen::Matrix3d, kBlocks> inverse_;
  std::array<std::vector<Eigen::Matrix3d>, kBlocks> below_;
};

}  // namespace mdvae
