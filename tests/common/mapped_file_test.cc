#include "common/mapped_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "common/atomic_file.h"
#include "common/error.h"
#include "test_support.h"

namespace mdvae {
namespace {

TEST(MappedFile, HoldsTheFilesBytesAndOutlivesItsReplacement) {
  const std::string path = testing::TempDir() + "/mapped.bin";
  std::string bytes(3 * 4096 + 17, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 7 + 3);
  WriteFileAtomically(path, bytes);
  const MappedFile file(path);
  EXPECT_EQ(file.bytes(), bytes);
  EXPECT_EQ(ReadFileToString(path), bytes);  // the reader a mapping replaces agrees
  // An output written over it goes to a new file renamed into place: the mapping keeps the old bytes.
  WriteFileAtomically(path, "replaced");
  EXPECT_EQ(file.bytes(), bytes);
  EXPECT_EQ(MappedFile(path).bytes(), "replaced");
}

TEST(MappedFile, EmptyAndMissingFiles) {
  const std::string path = testing::TempDir() + "/empty.bin";
  std::ofstream(path).close();
  EXPECT_EQ(MappedFile(path).bytes(), "");  // nothing to map: read (as nothing)
  EXPECT_EQ(testing::ErrorOf([] { MappedFile("/nonexistent_mdvae/x.npz"); }),
            "/nonexistent_mdvae/x.npz: cannot open for reading (missing or unreadable)");
}

}  // namespace
}  // namespace mdvae
