#include "smpl/default_body.h"

#include <cstdlib>
#include <filesystem>

#include "common/error.h"

namespace mdvae {

std::string DefaultBodyPath() {
  if (const char* env = std::getenv("MDVAE_BODY")) return env;
  return std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz";
}

std::string ResolveBodyPath(const std::string& path) {
  const std::string resolved = path.empty() ? DefaultBodyPath() : path;
  if (!std::filesystem::exists(resolved)) {
    throw Error(resolved, "body model not found (run `mdvae make-body` or pass --body)");
  }
  return resolved;
}

}  // namespace mdvae
