#include "test_support.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace mdvae::testing {
namespace fs = std::filesystem;

std::string SourceDir() { return MDVAE_SOURCE_DIR; }

std::string SharedDataDir() {
  if (const char* env = std::getenv("MDVAE_SHARED_DIR")) {
    fs::path p = fs::path(env) / "data";
    return fs::is_directory(p) ? p.string() : "";
  }
  fs::path p = fs::path(MDVAE_SOURCE_DIR).parent_path() / "shared" / "data";
  return fs::is_directory(p) ? p.string() : "";
}

namespace {
struct TempRoot {
  fs::path path;
  TempRoot() {
    std::string tmpl = (fs::temp_directory_path() / "mdvae_test_XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempRoot() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};
}  // namespace

std::string TempDir() {
  static TempRoot root;
  static int counter = 0;
  fs::path dir = root.path / std::to_string(counter++);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace mdvae::testing
