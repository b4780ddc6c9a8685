// Helpers shared by every test program.
#pragma once

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <string>

#include "common/error.h"

namespace mdvae {
// float64 tensor options for tests: one definition, since unity builds merge test files.
inline const torch::TensorOptions kF64 = torch::TensorOptions().dtype(torch::kFloat64);
}  // namespace mdvae

namespace mdvae::testing {

// The repository root (for data/ and tests/fixtures/).
std::string SourceDir();
// ../shared/data beside the repository, or $MDVAE_SHARED_DIR/data; "" if absent.
std::string SharedDataDir();
// A fresh, empty temporary directory, removed at process exit.
std::string TempDir();

// Largest absolute elementwise difference, compared in float64.
inline double MaxAbsDiff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>();
}

// The what() of the mdvae::Error `f` throws ("" and a test failure if none), so
// tests can compare the exact one-line message.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an mdvae::Error";
  return "";
}

}  // namespace mdvae::testing

// Skips the current test with a message when ../shared is not there
// (a user's clone has only the repository).
#define MDVAE_REQUIRE_SHARED_DATA(var)                                              \
  const std::string var = ::mdvae::testing::SharedDataDir();                        \
  if (var.empty()) {                                                                \
    GTEST_SKIP() << "../shared/data not found (set MDVAE_SHARED_DIR); skipping"; \
  }
