#include "study/pareto.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mdvae {
namespace {

TEST(StudyPareto, FrontOfAHandMadeSet) {
  // (ms/frame, MPJPE):      0 fast+bad  1 dominated by 0  2 middle  3 dominated by 2  4 slow+best
  //                          5 same cost as 2, worse      6 NaN never on the front
  const std::vector<ParetoPoint> p = {{0.01, 60}, {0.02, 61}, {1.0, 40}, {2.0, 45}, {100, 30}, {1.0, 41}, {NAN, 1}};
  EXPECT_EQ(ParetoFront(p), (std::vector<size_t>{0, 2, 4}));
  // A point that is better on both removes the rest.
  std::vector<ParetoPoint> q = p;
  q.push_back({0.001, 10});
  EXPECT_EQ(ParetoFront(q), (std::vector<size_t>{7}));
  // Exact duplicates: the first is kept, once.
  EXPECT_EQ(ParetoFront({{1, 1}, {1, 1}, {0.5, 2}}), (std::vector<size_t>{2, 0}));
  EXPECT_TRUE(ParetoFront({}).empty());
}

}  // namespace
}  // namespace mdvae
