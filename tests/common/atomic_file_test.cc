#include "common/atomic_file.h"

#include <sys/wait.h>
#include <unistd.h>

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

TEST(RemoveStaleTemporaries, RemovesOnlyTheTemporariesOfProcessesThatAreGone) {
  const std::string dir = testing::TempDir();
  // A pid that no longer runs: a child that has exited and been reaped.
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const std::string dead = dir + "/checkpoint.npz.tmp." + std::to_string(child);
  const std::string mine = dir + "/best.npz.tmp." + std::to_string(::getpid());
  for (const std::string& p : {dead, mine, dir + "/notes.tmp.txt", dir + "/checkpoint.npz"}) {
    WriteFileAtomically(p, "x");
  }
  EXPECT_EQ(RemoveStaleTemporaries(dir), 1);
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(mine));  // a writer still at work
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.tmp.txt"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoint.npz"));
  EXPECT_EQ(RemoveStaleTemporaries(dir + "/absent"), 0);
}

TEST(CheckNotAnInput, RefusesSameFile) {
  const std::string path = testing::TempDir() + "/in.npz";
  WriteFileAtomically(path, "x");
  EXPECT_THROW(CheckNotAnInput(path, {path}), Error);
  EXPECT_NO_THROW(CheckNotAnInput(path + ".other", {path}));
}

}  // namespace
}  // namespace mdvae
