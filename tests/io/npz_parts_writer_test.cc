// NpzPartsWriter: an archive assembled from pieces of its arrays reads back as the whole
// arrays written at once, its bad calls are refused by name, and it leaves no temporaries.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <filesystem>

#include "common/error.h"
#include "io/npz.h"
#include "io/npz_parts_writer.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

NpyArray PartsRamp(std::vector<int64_t> shape, double start) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  std::vector<double> v(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) v[static_cast<size_t>(i)] = start + 0.5 * static_cast<double>(i);
  return NpyArray::FromDoubles(std::move(shape), v);
}

NpyArray RowsOf(const NpyArray& a, int64_t begin, int64_t end) {
  const size_t row = a.data.size() / static_cast<size_t>(a.shape[0]);
  NpyArray out = a;
  out.shape[0] = end - begin;
  out.data.assign(a.data.begin() + static_cast<std::ptrdiff_t>(row * begin),
                  a.data.begin() + static_cast<std::ptrdiff_t>(row * end));
  return out;
}

int RegularFilesIn(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(NpzPartsWriter, PiecesReadBackAsTheWholeArraysInTheirOrder) {
  const std::string dir = testing::TempDir();
  const NpyArray joints = PartsRamp({7, 2, 3}, 1.0);
  NpyArray mask = NpyArray::FromBytes(DType::kBool, {7, 2}, std::vector<uint8_t>(14, 1).data());
  mask.data[5] = 0;
  const NpyArray betas = PartsRamp({4}, -2.0);
  {
    NpzPartsWriter w(dir + "/out.npz");
    for (const auto& [b, e] : std::vector<std::pair<int64_t, int64_t>>{{0, 3}, {3, 3}, {3, 7}}) {
      w.Append("joints", RowsOf(joints, b, e));
      if (b == 0) w.Set("betas", betas);
      w.Append("mask", RowsOf(mask, b, e));
    }
    EXPECT_EQ(w.rows("joints"), 7);
    EXPECT_EQ(w.rows("betas"), 0);
    EXPECT_FALSE(fs::exists(dir + "/out.npz"));  // nothing in place before Commit
    EXPECT_EQ(RegularFilesIn(dir), 2);                  // a temporary per appended key
    w.Commit();
  }
  EXPECT_EQ(RegularFilesIn(dir), 1);
  const Npz read = ReadNpz(dir + "/out.npz");
  EXPECT_EQ(read.Keys(), (std::vector<std::string>{"joints", "betas", "mask"}));
  for (const auto& [key, want] : std::vector<std::pair<std::string, NpyArray>>{
           {"joints", joints}, {"betas", betas}, {"mask", mask}}) {
    EXPECT_EQ(read.Get(key).shape, want.shape) << key;
    EXPECT_EQ(read.Get(key).dtype, want.dtype) << key;
    EXPECT_EQ(read.Get(key).data, want.data) << key;
  }
  // Byte for byte the archive WriteNpz stores for the same arrays.
  Npz whole;
  whole.Set("joints", joints);
  whole.Set("betas", betas);
  whole.Set("mask", mask);
  WriteNpz(dir + "/whole.npz", whole, /*compress=*/false);
  EXPECT_EQ(testing::ReadBytes(dir + "/out.npz"), testing::ReadBytes(dir + "/whole.npz"));
}

TEST(NpzPartsWriter, RefusesRowsThatDoNotContinueAndLeavesNothingUncommitted) {
  const std::string dir = testing::TempDir();
  const std::string out = dir + "/out.npz";
  {
    NpzPartsWriter w(out);
    w.Append("joints", PartsRamp({2, 3}, 0));
    EXPECT_EQ(ErrorOf([&] { w.Append("joints", PartsRamp({2, 4}, 0)); }),
              out + ": key 'joints': rows of <f8 (2, 4) do not continue <f8 rows of shape (3,)");
    EXPECT_EQ(ErrorOf([&] { w.Append("joints", NpyArray::FromFloats({2, 3}, std::vector<float>(6))); }),
              out + ": key 'joints': rows of <f4 (2, 3) do not continue <f8 rows of shape (3,)");
    EXPECT_EQ(ErrorOf([&] { w.Append("fps", NpyArray::FromDoubles({}, {30.0})); }),
              out + ": key 'fps': only numeric arrays of at least one axis can be appended");
    EXPECT_EQ(ErrorOf([&] { w.Append("gender", NpyArray::FromString("neutral")); }),
              out + ": key 'gender': only numeric arrays of at least one axis can be appended");
    EXPECT_EQ(ErrorOf([&] { w.Set("joints", PartsRamp({2, 3}, 0)); }),
              out + ": key 'joints': has appended rows, cannot be Set whole");
    w.Set("betas", PartsRamp({3}, 0));
    EXPECT_EQ(ErrorOf([&] { w.Append("betas", PartsRamp({1}, 0)); }),
              out + ": key 'betas': was Set as a whole array, cannot be appended to");
    EXPECT_EQ(w.rows("joints"), 2);
  }  // dropped without Commit: no archive, no temporaries
  EXPECT_EQ(RegularFilesIn(dir), 0);
  NpzPartsWriter w(out);
  w.Set("a", PartsRamp({1}, 0));
  w.Commit();
  EXPECT_EQ(ErrorOf([&] { w.Commit(); }), out + ": committed twice");
  EXPECT_EQ(ErrorOf([&] { w.Append("b", PartsRamp({1}, 0)); }), out + ": key 'b': appended after Commit()");
}

// A file-size limit makes write() fail as a full disk does (EFBIG for ENOSPC); SIGXFSZ is
// ignored, as a full disk sends no signal. The previous file stays, no temporary is left.
TEST(NpzPartsWriter, AFailedWriteNamesTheKeyAndKeepsThePreviousFile) {
  const std::string dir = testing::TempDir();
  const std::string out = dir + "/out.npz";
  std::ofstream(out, std::ios::binary) << "previous";
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = signal(SIGXFSZ, SIG_IGN);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string error;
  {
    NpzPartsWriter w(out);
    error = ErrorOf([&] {
      for (int k = 0; k < 10; ++k) w.Append("joints", PartsRamp({1000, 3}, k));  // 24 KB a piece
    });
  }
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, old_handler);
  EXPECT_THAT(error, HasSubstr(out + ": key 'joints': cannot write its rows ("));
  EXPECT_EQ(testing::ReadBytes(out), "previous");
  EXPECT_EQ(RegularFilesIn(dir), 1);
}

}  // namespace
}  // namespace mdvae
