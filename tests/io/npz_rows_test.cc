// NpzRows: ranges of rows read from a stored entry equal the same rows of the whole array
// (and a deflated entry's, sliced), and a lying header, a missing key, a 0-d array, a file
// shortened after opening and a damaged byte (by the CRC-32, at the last row) are refused by name.
#include "io/npz_rows.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "io/internal/zip_archive.h"
#include "io/npy_header.h"
#include "io/npz.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

NpyArray RampRows(std::vector<int64_t> shape) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  std::vector<double> v(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) v[static_cast<size_t>(i)] = 0.25 * static_cast<double>(i) - 3.0;
  return NpyArray::FromDoubles(std::move(shape), v);
}

TEST(NpzRows, RangesOfRowsAreThoseOfTheWholeArrayStoredOrDeflated) {
  const NpyArray joints = RampRows({7, 2, 3});
  std::vector<uint8_t> bits(14, 1);
  bits[3] = 0;
  const NpyArray mask = NpyArray::FromBytes(DType::kBool, {7, 2}, bits.data());
  for (const bool compress : {false, true}) {
    const std::string path = testing::TempDir() + "/rows.npz";
    Npz npz;
    npz.Set("joints", joints);
    npz.Set("mask", mask);
    WriteNpz(path, npz, compress);
    const NpzRows j(path, "joints"), m(path, "mask");
    EXPECT_EQ(j.by_rows(), !compress);
    EXPECT_EQ(j.shape(), joints.shape);
    EXPECT_EQ(m.dtype(), DType::kBool);
    for (const auto& [b, e] : std::vector<std::pair<int64_t, int64_t>>{{0, 7}, {2, 5}, {6, 7}, {3, 3}}) {
      const NpyArray got = j.Read(b, e);
      EXPECT_EQ(got.shape, (std::vector<int64_t>{e - b, 2, 3}));
      EXPECT_EQ(got.data, std::vector<uint8_t>(joints.data.begin() + b * 48, joints.data.begin() + e * 48))
          << b << " " << e << " " << compress;
      const NpyArray got_mask = m.Read(b, e);
      EXPECT_EQ(got_mask.data, std::vector<uint8_t>(mask.data.begin() + b * 2, mask.data.begin() + e * 2));
    }
    EXPECT_EQ(testing::ErrorOf([&] { j.Read(5, 8); }), path + ": key 'joints': rows [5, 8) outside its 7 rows");
  }
}

TEST(NpzRows, LyingHeadersMissingKeysAndShortenedFilesAreRefusedByName) {
  const std::string path = testing::TempDir() + "/lying.npz";
  {
    // A stored entry whose header declares 10 rows of 3 doubles and holds 5.
    std::ofstream out(path, std::ios::binary);
    ZipWriteOptions options;
    options.compress = false;
    ZipStreamWriter zip(out, options);
    zip.Add("joints.npy", FormatNpyHeader("<f8", false, {10, 3}) + std::string(5 * 3 * 8, '\0'));
    zip.Finish();
  }
  EXPECT_EQ(testing::ErrorOf([&] { NpzRows(path, "joints"); }),
            path + ": key 'joints': declares shape (10, 3) but holds 120 bytes of data");
  EXPECT_EQ(testing::ErrorOf([&] { NpzRows(path, "mask"); }), path + ": missing key 'mask'");

  const std::string good = testing::TempDir() + "/good.npz";
  Npz npz;
  npz.Set("joints", RampRows({100, 3}));
  npz.Set("fps", NpyArray::FromDoubles({}, {30.0}));
  WriteNpz(good, npz, /*compress=*/false);
  const NpzRows fps(good, "fps");
  EXPECT_TRUE(fps.shape().empty());
  EXPECT_EQ(fps.rows(), 0);
  EXPECT_EQ(testing::ErrorOf([&] { fps.Read(0, 0); }), good + ": key 'fps': is a 0-d array, it has no rows");
  const NpzRows rows(good, "joints");
  std::filesystem::resize_file(good, 200);  // another program rewrote it meanwhile
  EXPECT_EQ(testing::ErrorOf([&] { rows.Read(0, 100); }),
            good + ": key 'joints': cannot read rows [0, 100) (the file is shorter than it was)");
}

// One flipped bit in the last row: a value off by one unit in the last place, which no value
// check sees; the read that completes the rows from row 0 on refuses it in ReadNpz's words.
TEST(NpzRows, ADamagedEntryIsRefusedByTheReadThatReachesItsLastRowAsReadNpzRefusesIt) {
  const std::string path = testing::TempDir() + "/damaged.npz";
  const NpyArray joints = RampRows({100, 3});
  Npz npz;
  npz.Set("joints", joints);
  WriteNpz(path, npz, /*compress=*/false);
  {
    const NpzRows intact(path, "joints");
    EXPECT_NO_THROW(intact.Read(0, 40));
    EXPECT_NO_THROW(intact.Read(30, 80));
    EXPECT_NO_THROW(intact.Read(70, 100));
  }
  ASSERT_TRUE(testing::DamageLastElement(path, joints));
  const std::string whole = testing::ErrorOf([&] { ReadNpz(path); });
  EXPECT_NE(whole.find(path + ": entry 'joints.npy' fails its CRC-32 check (recorded "), std::string::npos) << whole;

  const NpzRows rows(path, "joints");
  const double last = rows.Read(99, 100).ToDoubles("last")[2];  // out of order: no check yet
  EXPECT_NE(last, joints.ToDoubles("joints")[299]);
  EXPECT_NEAR(last, joints.ToDoubles("joints")[299], 1e-12);
  EXPECT_NO_THROW(rows.Read(0, 40));
  EXPECT_NO_THROW(rows.Read(30, 80));
  EXPECT_EQ(testing::ErrorOf([&] { rows.Read(70, 100); }), whole);
}

}  // namespace
}  // namespace mdvae
