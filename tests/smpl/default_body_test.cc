#include "smpl/default_body.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "test_support.h"

namespace mdvae {
namespace {

TEST(DefaultBody, IsTheSourceTreesOpenBodyUnlessMdvaeBodyIsSet) {
  const char* env = std::getenv("MDVAE_BODY");
  const std::string expected = env ? env : std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz";
  EXPECT_EQ(DefaultBodyPath(), expected);
  EXPECT_EQ(ResolveBodyPath(""), expected);  // it exists: committed
  const std::string other = std::string(MDVAE_SOURCE_DIR) + "/data/body/README.md";
  EXPECT_EQ(ResolveBodyPath(other), other);  // a named file is taken as it is
}

TEST(DefaultBody, AMissingFileIsOneLine) {
  EXPECT_EQ(testing::ErrorOf([] { ResolveBodyPath("/nonexistent/body.npz"); }),
            "/nonexistent/body.npz: body model not found (run `mdvae make-body` or pass --body)");
}

}  // namespace
}  // namespace mdvae
