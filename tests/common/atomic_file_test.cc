#include "common/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.h"
#include "test_support.h"

namespace mdvae {
namespace {

TEST(AtomicFileWriter, CommitReplacesAndUncommittedLeavesNothing) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/out.bin";
  WriteFileAtomically(path, "first");
  EXPECT_EQ(ReadFileToString(path), "first");
  {
    AtomicFileWriter writer(path);
    writer.stream() << "second, abandoned";
  }  // no Commit(): the old contents stay, no temporary remains
  EXPECT_EQ(ReadFileToString(path), "first");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir),
                          std::filesystem::directory_iterator()), 1);
}

TEST(AtomicFileWriter, MissingFolderNamesThePath) {
  try {
    WriteFileAtomically("/nonexistent_dir_mdvae/x.npz", "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_mdvae/x.npz"), std::string::npos);
  }
}

TEST(CheckNotAnInput, RefusesSameFile) {
  const std::string path = testing::TempDir() + "/in.npz";
  WriteFileAtomically(path, "x");
  EXPECT_THROW(CheckNotAnInput(path, {path}), Error);
  EXPECT_NO_THROW(CheckNotAnInput(path + ".other", {path}));
}

}  // namespace
}  // namespace mdvae
