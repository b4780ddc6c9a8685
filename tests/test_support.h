// Helpers shared by every test program.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace mdvae::testing {

// The repository root (for data/ and tests/fixtures/).
std::string SourceDir();
// ../shared/data beside the repository, or $MDVAE_SHARED_DIR/data; "" if absent.
std::string SharedDataDir();
// A fresh, empty temporary directory, removed at process exit.
std::string TempDir();

}  // namespace mdvae::testing

// Skips the current test with a message when ../shared is not there
// (a user's clone has only the repository).
#define MDVAE_REQUIRE_SHARED_DATA(var)                                              \
  const std::string var = ::mdvae::testing::SharedDataDir();                        \
  if (var.empty()) {                                                                \
    GTEST_SKIP() << "../shared/data not found (set MDVAE_SHARED_DIR); skipping"; \
  }
