// C++ -> bytes -> C++ round trips, the exact header bytes numpy writes, and
// the tensor conversions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_torch/npy_tensor.h"
#include "io/npy_header.h"
#include "io/internal/zip_archive.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

using ::testing::HasSubstr;
using testing::Load;

TEST(SerializeNpy, ExactBytesOfA1dFloatArray) {
  NpyArray a;
  a.dtype = DType::kFloat32;
  a.shape = {2};
  const float values[2] = {1.0f, 2.0f};
  a.data.assign(reinterpret_cast<const uint8_t*>(values), reinterpret_cast<const uint8_t*>(values) + 8);
  // numpy 1.24: dict, 20 spaces of growth room for axis 0 ("2" has 1 of 21
  // digits), then padding to 128 bytes: 10 + 57 + 60 + 1.
  const std::string expected = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                               "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }" +
                               std::string(60, ' ') + "\n" + std::string("\x00\x00\x80\x3f\x00\x00\x00\x40", 8);
  EXPECT_EQ(SerializeNpy(a), expected);
}

TEST(SerializeNpy, ExactBytesOf0dInt64) {
  NpyArray a = NpyArray::FromTensor(torch::tensor(int64_t{7}));
  const std::string expected = std::string("\x93NUMPY\x01\x00\x76\x00", 10) +
                               "{'descr': '<i8', 'fortran_order': False, 'shape': (), }" +
                               std::string(62, ' ') + "\n" + std::string("\x07\0\0\0\0\0\0\0", 8);
  EXPECT_EQ(SerializeNpy(a), expected);
}

TEST(FormatNpyHeader, AlignsTo64AndPadsAFullBlockWhenAligned) {
  for (int rank = 0; rank < 30; ++rank) {
    const std::string h = FormatNpyHeader("<f8", false, std::vector<int64_t>(rank, 123456));
    EXPECT_EQ(h.size() % 64, 0u) << rank;
    EXPECT_EQ(h.back(), '\n');
    EXPECT_EQ(Load<uint16_t>(h, 8), h.size() - 10);
  }
  EXPECT_EQ(ShapeRepr({}), "()");
  EXPECT_EQ(ShapeRepr({3}), "(3,)");
  EXPECT_EQ(ShapeRepr({3, 4}), "(3, 4)");
}

TEST(NpyRoundTrip, EveryDtypeThroughTensors) {
  const std::vector<torch::Tensor> tensors = {
      torch::arange(12, torch::kFloat).reshape({3, 4}) * 0.25,
      torch::arange(6, torch::kDouble).reshape({1, 2, 3}) / 7.0,
      torch::arange(-4, 4, torch::kInt),
      torch::arange(5, torch::kLong) * (int64_t{1} << 40),
      torch::arange(200, 206, torch::kLong).to(torch::kByte),
      torch::arange(5, torch::kLong).remainder(2).eq(0),
      torch::tensor(3.25),
      torch::zeros({0, 3}, torch::kFloat),
  };
  for (const torch::Tensor& t : tensors) {
    const NpyArray a = NpyArray::FromTensor(t);
    const NpyArray b = ParseNpy(SerializeNpy(a), "round trip");
    EXPECT_EQ(b.dtype, a.dtype);
    EXPECT_EQ(b.shape, std::vector<int64_t>(t.sizes().begin(), t.sizes().end()));
    const torch::Tensor back = b.ToTensor();
    EXPECT_EQ(back.scalar_type(), t.scalar_type());
    EXPECT_TRUE(torch::equal(back, t)) << t;
  }
}

TEST(NpyRoundTrip, FromTensorMakesNonContiguousTensorsCOrder) {
  const torch::Tensor t = torch::arange(6, torch::kDouble).reshape({2, 3}).t();  // [[0,3],[1,4],[2,5]]
  const NpyArray a = NpyArray::FromTensor(t);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 2}));
  const double expected[6] = {0, 3, 1, 4, 2, 5};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(Load<double>(std::string(a.data.begin(), a.data.end()), 8 * i), expected[i]);
}

TEST(NpyRoundTrip, UnsupportedTensorDtype) {
  EXPECT_THAT(testing::ErrorOf([] { NpyArray::FromTensor(torch::zeros({2}, torch::kHalf)); }),
              HasSubstr("unsupported tensor dtype Half"));
  EXPECT_THAT(testing::ErrorOf([] { NpyArray::FromString("x").ToTensor(); }), HasSubstr("string"));
}

TEST(NpyRoundTrip, UnicodeStrings) {
  for (const std::string s : {"female", "", "Zo\xc3\xab \xe2\x98\x83 \xf0\x9d\x84\x9e"}) {
    const std::string bytes = SerializeNpy(NpyArray::FromString(s));
    const NpyArray b = ParseNpy(bytes, "string");
    EXPECT_EQ(b.dtype, DType::kUnicode);
    EXPECT_TRUE(b.shape.empty());
    EXPECT_EQ(b.text, s);
  }
  // "Zoë ☃ 𝄞" is 7 code points: '<U7' with 28 bytes of UTF-32LE.
  const std::string bytes = SerializeNpy(NpyArray::FromString("Zo\xc3\xab \xe2\x98\x83 \xf0\x9d\x84\x9e"));
  EXPECT_THAT(bytes, HasSubstr("'descr': '<U7'"));
  EXPECT_EQ(bytes.size(), 128u + 28u);
  EXPECT_EQ(Load<uint32_t>(bytes, 128 + 24), 0x1D11Eu);
  EXPECT_THAT(testing::ErrorOf([] { SerializeNpy(NpyArray::FromString("bad \xff")); }), HasSubstr("not valid UTF-8"));
}

TEST(NpyRoundTrip, ScalarAsDouble) {
  EXPECT_EQ(NpyArray::FromTensor(torch::tensor({42}, torch::kInt)).ScalarAsDouble("x"), 42.0);
  EXPECT_EQ(NpyArray::FromTensor(torch::tensor(1.5f)).ScalarAsDouble("x"), 1.5);
  EXPECT_EQ(NpyArray::FromTensor(torch::tensor(true)).ScalarAsDouble("x"), 1.0);
  EXPECT_EQ(testing::ErrorOf([] { NpyArray::FromTensor(torch::zeros({2})).ScalarAsDouble("fps"); }),
            "fps: expected a scalar, found an array of shape (2,)");
  EXPECT_EQ(testing::ErrorOf([] { NpyArray::FromString("male").ScalarAsDouble("fps"); }),
            "fps: expected a number, found the string 'male'");
}

TEST(NpyRoundTrip, WriteNpyReadNpy) {
  const std::string path = testing::TempDir() + "/a.npy";
  const torch::Tensor t = torch::arange(10, torch::kDouble).reshape({5, 2});
  WriteNpy(path, NpyArray::FromTensor(t));
  EXPECT_TRUE(torch::equal(ReadNpy(path).ToTensor(), t));
}

Npz SampleNpz() {
  Npz npz;
  npz.Set("poses", torch::arange(4 * 156, torch::kDouble).reshape({4, 156}) / 100.0);
  npz.Set("gender", NpyArray::FromString("male"));
  npz.Set("fps", torch::tensor(30.0));
  npz.Set("mask", torch::ones({3}, torch::kBool));
  return npz;
}

TEST(NpzRoundTrip, StoredAndDeflated) {
  for (bool compress : {false, true}) {
    const std::string path = testing::TempDir() + "/s.npz";
    WriteNpz(path, SampleNpz(), compress);
    const Npz npz = ReadNpz(path);
    EXPECT_EQ(npz.Keys(), (std::vector<std::string>{"poses", "gender", "fps", "mask"}));
    EXPECT_TRUE(torch::equal(npz.Tensor("poses"), SampleNpz().Tensor("poses")));
    EXPECT_EQ(npz.Get("gender").text, "male");
    EXPECT_EQ(npz.Get("fps").ScalarAsDouble("fps"), 30.0);
    EXPECT_TRUE(torch::equal(npz.Tensor("mask"), torch::ones({3}, torch::kBool)));
  }
}

TEST(NpzRoundTrip, SetReplacesInPlaceKeepingOrder) {
  Npz npz = SampleNpz();
  npz.Set("gender", NpyArray::FromString("female"));
  EXPECT_EQ(npz.Keys(), (std::vector<std::string>{"poses", "gender", "fps", "mask"}));
  EXPECT_EQ(npz.Get("gender").text, "female");
  EXPECT_EQ(testing::ErrorOf([&] { npz.Get("x"); }), "npz: missing key 'x'");
}

TEST(ZipArchive, ForcedZip64RoundTripAndLayout) {
  const std::vector<ZipEntry> entries = {{"a.npy", std::string(1000, 'a')}, {"b/c.npy", "hello"}};
  for (bool compress : {false, true}) {
    ZipWriteOptions options;
    options.compress = compress;
    options.force_zip64 = true;
    const std::string zip = BuildZipArchive(entries, options);
    EXPECT_NE(zip.find("PK\x06\x06"), std::string::npos);
    EXPECT_EQ(Load<uint32_t>(zip, zip.size() - 22 + 16), 0xFFFFFFFFu);  // cd offset only in zip64 record
    const auto back = ReadZipArchive(zip, "zip64");
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].name, "a.npy");
    EXPECT_EQ(back[0].data, entries[0].data);
    EXPECT_EQ(back[1].name, "b/c.npy");
    EXPECT_EQ(back[1].data, "hello");
  }
}

TEST(ZipArchive, StoredEntriesInPlaceViewTheArchiveAndAreStillChecked) {
  const std::vector<ZipEntry> entries = {{"a.npy", std::string(1000, 'a')}, {"b.npy", "hello"}};
  for (bool compress : {false, true}) {
    ZipWriteOptions write;
    write.compress = compress;
    std::string zip = BuildZipArchive(entries, write);
    ZipReadOptions read;
    read.stored_in_place = true;
    const auto back = ReadZipArchive(zip, "in place", read);
    ASSERT_EQ(back.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(back[k].bytes(), entries[k].data);
      // Stored: a view into `zip` and no copy; deflated: inflated into data as before.
      EXPECT_EQ(back[k].in_place.data() != nullptr, !compress);
      if (!compress) {
        EXPECT_GE(back[k].in_place.data(), zip.data());
        EXPECT_LE(back[k].in_place.data() + back[k].in_place.size(), zip.data() + zip.size());
        EXPECT_TRUE(back[k].data.empty());
      }
    }
    if (compress) continue;
    zip[zip.find("hello")] = 'j';  // the CRC still guards a stored entry read in place
    EXPECT_NE(testing::ErrorOf([&] { ReadZipArchive(zip, "in place", read); }).find("fails its CRC-32 check"),
              std::string::npos);
  }
}

TEST(ZipArchive, OutputIsDeterministicAndDeflateShrinks) {
  const std::vector<ZipEntry> entries = {{"z.npy", std::string(10000, '\0')}};
  ZipWriteOptions deflate, store;
  store.compress = false;
  EXPECT_EQ(BuildZipArchive(entries, deflate), BuildZipArchive(entries, deflate));
  EXPECT_LT(BuildZipArchive(entries, deflate).size(), 200u);
  EXPECT_EQ(BuildZipArchive(entries, store).size(), 10000u + 30 + 5 + 46 + 5 + 22);
}

}  // namespace
}  // namespace mdvae
