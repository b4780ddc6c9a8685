// Files written here are loaded by numpy itself (when an interpreter with
// numpy is installed; skipped otherwise).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "io_torch/npy_tensor.h"
#include "io/internal/zip_archive.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

// The first of python3 / /usr/bin/python3 that can import numpy, or "".
const std::string& NumpyPython() {
  static const std::string python = [] {
    for (const char* candidate : {"python3", "/usr/bin/python3"}) {
      const std::string probe = std::string(candidate) + " -c 'import numpy' >/dev/null 2>&1";
      if (std::system(probe.c_str()) == 0) return std::string(candidate);
    }
    return std::string();
  }();
  return python;
}

// Runs `script` with sys.argv[1] = path; returns its exit status.
int RunPython(const std::string& script, const std::string& path) {
  const std::string file = testing::TempDir() + "/check.py";
  std::ofstream(file) << script;
  const std::string command = NumpyPython() + " " + file + " " + path;
  return std::system(command.c_str());
}

#define MDVAE_REQUIRE_NUMPY()                                                          \
  if (NumpyPython().empty()) {                                                         \
    GTEST_SKIP() << "no python3 with numpy found (python3, /usr/bin/python3); skipping"; \
  }

Npz AmassLike() {
  Npz npz;
  npz.Set("poses", torch::arange(4 * 156, torch::kDouble).reshape({4, 156}) / 100.0);
  npz.Set("trans", torch::arange(12, torch::kFloat).reshape({4, 3}));
  npz.Set("frames", torch::arange(-2, 3, torch::kInt));
  npz.Set("ids", torch::arange(3, torch::kLong) * (int64_t{1} << 40));
  npz.Set("bytes", torch::arange(3, torch::kLong).to(torch::kByte) * 100);
  npz.Set("mask", torch::arange(4, torch::kLong).eq(1));
  npz.Set("gender", NpyArray::FromString("Zo\xc3\xab"));
  npz.Set("mocap_framerate", torch::tensor(120.0));
  return npz;
}

const char* kCheckAmassLike = R"(
import sys
import numpy as np
z = np.load(sys.argv[1])
assert list(z.keys()) == ['poses', 'trans', 'frames', 'ids', 'bytes', 'mask', 'gender', 'mocap_framerate'], list(z.keys())
assert z['poses'].dtype == np.float64 and np.array_equal(z['poses'], np.arange(624).reshape(4, 156) / 100.0)
assert z['trans'].dtype == np.float32 and np.array_equal(z['trans'], np.arange(12).reshape(4, 3))
assert z['frames'].dtype == np.int32 and np.array_equal(z['frames'], np.arange(-2, 3))
assert z['ids'].dtype == np.int64 and np.array_equal(z['ids'], np.arange(3) << 40)
assert z['bytes'].dtype == np.uint8 and np.array_equal(z['bytes'], [0, 100, 200])
assert z['mask'].dtype == np.bool_ and np.array_equal(z['mask'], np.arange(4) == 1)
assert z['gender'].shape == () and z['gender'].dtype == np.dtype('<U3') and str(z['gender']) == 'Zo\u00eb'
assert z['mocap_framerate'].shape == () and float(z['mocap_framerate']) == 120.0
)";

TEST(NumpyInterop, NumpyLoadsWriteNpzStoredAndDeflated) {
  MDVAE_REQUIRE_NUMPY();
  for (bool compress : {true, false}) {
    const std::string path = testing::TempDir() + "/amass_like.npz";
    WriteNpz(path, AmassLike(), compress);
    EXPECT_EQ(RunPython(kCheckAmassLike, path), 0) << "compress=" << compress;
  }
}

TEST(NumpyInterop, NumpyLoadsForcedZip64) {
  MDVAE_REQUIRE_NUMPY();
  std::vector<ZipEntry> entries;
  entries.push_back({"a.npy", SerializeNpy(NpyArray::FromTensor(torch::arange(5, torch::kDouble) * 0.25))});
  entries.push_back({"b.npy", SerializeNpy(NpyArray::FromTensor(torch::arange(4, torch::kLong) - 2))});
  for (bool compress : {true, false}) {
    ZipWriteOptions options;
    options.compress = compress;
    options.force_zip64 = true;
    const std::string path = testing::WriteTemp("zip64.npz", BuildZipArchive(entries, options));
    EXPECT_EQ(RunPython(R"(
import sys, zipfile
import numpy as np
assert zipfile.ZipFile(sys.argv[1]).testzip() is None
z = np.load(sys.argv[1])
assert np.array_equal(z['a'], np.arange(5) * 0.25) and np.array_equal(z['b'], np.arange(4) - 2)
)",
                        path),
              0);
  }
}

TEST(NumpyInterop, UnsupportedEntriesAreWrittenBackIntact) {
  MDVAE_REQUIRE_NUMPY();
  const std::string path = testing::TempDir() + "/mixed.npz";
  WriteNpz(path, ReadNpz(testing::NpyFixture("mixed_unsupported.npz")));
  EXPECT_EQ(RunPython(R"(
import sys
import numpy as np
z = np.load(sys.argv[1])
assert z['small'].dtype == np.int16 and np.array_equal(z['small'], [0, 1, 2])
assert np.array_equal(z['good'], [0, 1, 2])
)",
                      path),
            0);
}

}  // namespace
}  // namespace mdvae
