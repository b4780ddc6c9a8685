// Reads the .npy files numpy wrote (tests/fixtures/make_numpy_fixtures.py)
// and checks every value against the formula the script used.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_torch/npy_tensor.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

using ::testing::HasSubstr;
using testing::NpyFixture;

template <typename T>
std::vector<T> Values(const NpyArray& a) {
  EXPECT_EQ(a.data.size(), a.numel() * sizeof(T));
  std::vector<T> out(a.numel());
  std::memcpy(out.data(), a.data.data(), a.data.size());
  return out;
}

TEST(NpyFixtures, Float32) {
  const NpyArray a = ReadNpy(NpyFixture("f4.npy"));
  EXPECT_EQ(a.dtype, DType::kFloat32);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 4}));
  const auto v = Values<float>(a);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(v[i], i * 0.5f - 1.0f) << i;
}

TEST(NpyFixtures, Float64) {
  const NpyArray a = ReadNpy(NpyFixture("f8.npy"));
  EXPECT_EQ(a.dtype, DType::kFloat64);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3}));
  const auto v = Values<double>(a);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v[i], i / 3.0) << i;
}

TEST(NpyFixtures, Int32) {
  const NpyArray a = ReadNpy(NpyFixture("i4.npy"));
  EXPECT_EQ(a.dtype, DType::kInt32);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{10}));
  const auto v = Values<int32_t>(a);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(v[i], i - 5);
}

TEST(NpyFixtures, Int64) {
  const NpyArray a = ReadNpy(NpyFixture("i8.npy"));
  EXPECT_EQ(a.dtype, DType::kInt64);
  EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 2}));
  const auto v = Values<int64_t>(a);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v[i], i * 1000000000000LL - 3);
}

TEST(NpyFixtures, UInt8AndBool) {
  const NpyArray u = ReadNpy(NpyFixture("u1.npy"));
  EXPECT_EQ(u.dtype, DType::kUInt8);
  EXPECT_EQ(u.data, (std::vector<uint8_t>{0, 50, 100, 150, 200}));
  const NpyArray b = ReadNpy(NpyFixture("b1.npy"));
  EXPECT_EQ(b.dtype, DType::kBool);
  EXPECT_EQ(b.shape, (std::vector<int64_t>{7}));
  EXPECT_EQ(b.data, (std::vector<uint8_t>{1, 0, 0, 1, 0, 0, 1}));
  const torch::Tensor t = b.ToTensor();
  EXPECT_EQ(t.scalar_type(), torch::kBool);
  EXPECT_EQ(t.sum().item<int64_t>(), 3);
}

TEST(NpyFixtures, FortranOrderIsTransposedToC) {
  const NpyArray a = ReadNpy(NpyFixture("fortran_f8.npy"));
  EXPECT_EQ(a.shape, (std::vector<int64_t>{2, 3, 4}));
  const auto v = Values<double>(a);
  // np.arange(24).reshape(2, 3, 4): element (i, j, k) = 12 i + 4 j + k, now in C order.
  for (int i = 0; i < 24; ++i) EXPECT_EQ(v[i], i);
}

TEST(NpyFixtures, BigEndianIsByteSwapped) {
  const NpyArray f = ReadNpy(NpyFixture("big_endian_f8.npy"));
  EXPECT_EQ(f.dtype, DType::kFloat64);
  const auto fv = Values<double>(f);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(fv[i], 1.5 * i);
  const NpyArray n = ReadNpy(NpyFixture("big_endian_i4.npy"));
  EXPECT_EQ(n.dtype, DType::kInt32);
  const auto nv = Values<int32_t>(n);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(nv[i], i - 3);
}

TEST(NpyFixtures, ZeroDimensionalScalar) {
  const NpyArray a = ReadNpy(NpyFixture("scalar_f8.npy"));
  EXPECT_TRUE(a.shape.empty());
  EXPECT_EQ(a.numel(), 1);
  EXPECT_EQ(a.ScalarAsDouble("scalar"), 2.5);
  const torch::Tensor t = a.ToTensor();
  EXPECT_EQ(t.dim(), 0);
  EXPECT_EQ(t.item<double>(), 2.5);
}

TEST(NpyFixtures, Strings) {
  const NpyArray u = ReadNpy(NpyFixture("string_u6.npy"));
  EXPECT_EQ(u.dtype, DType::kUnicode);
  EXPECT_EQ(u.text, "female");
  const NpyArray s = ReadNpy(NpyFixture("string_s4.npy"));
  EXPECT_EQ(s.dtype, DType::kBytes);
  EXPECT_EQ(s.text, "male");
  const NpyArray o = ReadNpy(NpyFixture("object_str.npy"));
  EXPECT_EQ(o.dtype, DType::kUnicode);
  EXPECT_EQ(o.text, "male");
  // Pickle protocols 2 and 4 (1-element object arrays, UTF-8 out).
  EXPECT_EQ(ReadNpy(NpyFixture("object_str_protocol2.npy")).text, "f\xc3\xa9male");
  EXPECT_EQ(ReadNpy(NpyFixture("object_bytes_protocol2.npy")).text, "male");
  EXPECT_EQ(ReadNpy(NpyFixture("object_str_protocol4.npy")).text, "f\xc3\xa9male");
}

TEST(NpyFixtures, HeaderVersions2And3) {
  for (const char* name : {"v2_f4.npy", "v3_f4.npy"}) {
    const NpyArray a = ReadNpy(NpyFixture(name));
    EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 4})) << name;
    const auto v = Values<float>(a);
    for (int i = 0; i < 12; ++i) EXPECT_EQ(v[i], i * 0.5f - 1.0f) << name;
  }
}

TEST(NpyFixtures, UnsupportedDtypeNamesFileAndDtype) {
  const std::string path = NpyFixture("unsupported_i2.npy");
  EXPECT_THAT(testing::ErrorOf([&] { ReadNpy(path); }), HasSubstr(path + ": unsupported dtype '<i2'"));
}

// Re-serialising what numpy wrote gives numpy's bytes exactly.
TEST(NpyFixtures, SerializeReproducesNumpyBytes) {
  for (const char* name : {"f4.npy", "f8.npy", "i4.npy", "i8.npy", "u1.npy", "b1.npy", "scalar_f8.npy",
                           "string_u6.npy", "string_s4.npy"}) {
    const std::string bytes = testing::ReadBytes(NpyFixture(name));
    EXPECT_EQ(SerializeNpy(ParseNpy(bytes, name)), bytes) << name;
  }
}

}  // namespace
}  // namespace mdvae
