#include "bodyfit/internal/tree_block_cholesky.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <numeric>
#include <random>

#include "common/error.h"
#include "fitting/body_skeleton.h"
#include "fitting/synthetic_body.h"

namespace mdvae {
namespace {

using Matrix = TreeBlockCholesky::Matrix;
using Vector = TreeBlockCholesky::Vector;

// J^T J + I for a random J with the frame fit's sparsity: joint j's 3 rows depend on the
// rotations of j's proper ancestors and on the translation (block kFitJoints).
Matrix PatternedNormalMatrix(const std::vector<int>& parents, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(3 * kFitJoints, kFrameParams);
  for (int joint = 0; joint < kFitJoints; ++joint) {
    std::vector<int> blocks = {kFitJoints};
    for (int a = parents[joint]; a >= 0; a = parents[a]) blocks.push_back(a);
    for (const int b : blocks) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) j(3 * joint + r, 3 * b + c) = g(rng);
      }
    }
  }
  return j.transpose() * j + Matrix::Identity();
}

void ExpectSolvesLikeADenseCholesky(const std::vector<int>& parents, uint32_t seed) {
  std::mt19937 rng(seed);
  const Matrix a = PatternedNormalMatrix(parents, rng);
  std::normal_distribution<double> g(0.0, 1.0);
  Vector b;
  for (int i = 0; i < kFrameParams; ++i) b[i] = g(rng);
  TreeBlockCholesky tree(parents);
  ASSERT_TRUE(tree.Factor(a - Matrix::Identity(), Vector::Ones()));  // the identity as the added diagonal
  const Vector x = tree.Solve(b);
  const Vector reference = Eigen::LLT<Matrix>(a).solve(b);
  EXPECT_LT((x - reference).norm(), 1e-9 * reference.norm());
  EXPECT_LT((a * x - b).norm(), 1e-9 * b.norm());
}

TEST(TreeBlockCholesky, SolvesTheSmplTreesNormalEquationsLikeADenseCholesky) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  for (uint32_t seed : {1u, 2u, 3u}) ExpectSolvesLikeADenseCholesky(s.parents, seed);
}

TEST(TreeBlockCholesky, SolvesATreeWhoseParentsComeAfterTheirChildren) {
  // Joints numbered in a random order: elimination follows depth, not index.
  std::mt19937 rng(7);
  std::vector<int> perm(kFitJoints);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin() + 1, perm.end(), rng);
  std::vector<int> parents(kFitJoints, -1);
  for (int i = 1; i < kFitJoints; ++i) parents[perm[i]] = perm[std::uniform_int_distribution<int>(0, i - 1)(rng)];
  bool later_parent = false;
  for (int j = 1; j < kFitJoints; ++j) later_parent |= parents[j] > j;
  ASSERT_TRUE(later_parent);
  ExpectSolvesLikeADenseCholesky(parents, 11);
}

TEST(TreeBlockCholesky, RefusesAMatrixThatIsNotPositiveDefinite) {
  const BodySkeleton s = MakeBodySkeleton(testing::SyntheticBodyModelData());
  std::mt19937 rng(5);
  Matrix a = PatternedNormalMatrix(s.parents, rng);
  a.block<3, 3>(0, 0) = -Eigen::Matrix3d::Identity();
  EXPECT_FALSE(TreeBlockCholesky(s.parents).Factor(a, Vector::Zero()));
}

TEST(TreeBlockCholesky, RejectsAParentListThatIsNotATree) {
  std::vector<int> parents(kFitJoints, 0);
  parents[0] = -1;
  parents[3] = 4;
  parents[4] = 3;  // a cycle that never reaches the root
  try {
    TreeBlockCholesky refused(parents);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "tree block Cholesky: joint 3 does not reach the root");
  }
}

}  // namespace
}  // namespace mdvae
