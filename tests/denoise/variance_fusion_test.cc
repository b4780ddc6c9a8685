#include "denoise/variance_fusion.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace mdvae {
namespace {


TEST(VarianceFusion, MatchesHandComputation) {
  const auto decoded = torch::tensor({10.0, 10.0, 10.0}, kF64);
  const auto observed = torch::tensor({20.0, 20.0, 20.0}, kF64);
  const auto mask = torch::tensor({1.0, 1.0, 0.0}, kF64);
  const auto v = torch::tensor({1.0, 4.0, 0.01}, kF64);
  const auto x = FuseEstimate(decoded, observed, mask, v, 1.0);
  EXPECT_NEAR(x[0].item<double>(), 15.0, 1e-12);             // equal variances: midpoint
  EXPECT_NEAR(x[1].item<double>(), (4 * 10 + 20) / 5.0, 1e-12);  // noisy obs: near decoded
  EXPECT_NEAR(x[2].item<double>(), 10.0, 1e-12);             // missing: decoded only
  // sigma_x^2 = 4 with v = 4: midpoint again.
  EXPECT_NEAR(FuseEstimate(decoded, observed, mask, v, 4.0)[1].item<double>(), 15.0, 1e-12);
}

TEST(VarianceFusion, InverseGammaMean) {
  EXPECT_NEAR(InverseGammaMean(torch::tensor({3.0}, kF64), torch::tensor({8.0}, kF64)).item<double>(),
              4.0, 1e-12);
}

}  // namespace
}  // namespace mdvae
