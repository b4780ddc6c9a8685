// Hand-built broken files: each must give one mdvae::Error "<path>: <problem>"
// naming the file (and key), never a crash or a huge allocation.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_torch/npy_tensor.h"
#include "io/internal/zip_archive.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::ErrorOf;
using testing::Store;
using testing::WriteTemp;

// magic + v1.0 + length + dict text + '\n' + data (no alignment padding).
std::string RawNpy(const std::string& dict, const std::string& data) {
  std::string out("\x93NUMPY\x01\x00", 8);
  const uint16_t len = static_cast<uint16_t>(dict.size() + 1);
  out += static_cast<char>(len & 0xFF);
  out += static_cast<char>(len >> 8);
  return out + dict + "\n" + data;
}

std::string NpyError(const std::string& bytes) {
  const std::string path = WriteTemp("bad.npy", bytes);
  const std::string message = ErrorOf([&] { ReadNpy(path); });
  EXPECT_THAT(message, StartsWith(path + ": "));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  return message.substr(std::min(message.size(), path.size() + 2));
}

std::string NpzError(const std::string& bytes) {
  const std::string path = WriteTemp("bad.npz", bytes);
  const std::string message = ErrorOf([&] { ReadNpz(path); });
  EXPECT_THAT(message, StartsWith(path + ": "));
  return message.substr(std::min(message.size(), path.size() + 2));
}

const std::string k12Floats(48, '\0');

TEST(BadNpy, MissingFile) {
  EXPECT_THAT(ErrorOf([] { ReadNpy("/nonexistent/x.npy"); }), StartsWith("/nonexistent/x.npy: cannot open"));
  EXPECT_THAT(ErrorOf([] { ReadNpz("/nonexistent/x.npz"); }), StartsWith("/nonexistent/x.npz: cannot open"));
}

TEST(BadNpy, WrongMagic) {
  EXPECT_THAT(NpyError("PK\x03\x04 not an npy"), StartsWith("not a .npy file (wrong magic"));
  EXPECT_THAT(NpyError(""), StartsWith("not a .npy file"));
}

TEST(BadNpy, TruncatedHeader) {
  const std::string good = RawNpy("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }", k12Floats);
  EXPECT_THAT(NpyError(good.substr(0, 8)), StartsWith("truncated npy header"));
  EXPECT_THAT(NpyError(good.substr(0, 30)), StartsWith("truncated npy header (declares 60 bytes, file has 20)"));
  std::string v9 = good;
  v9[6] = 9;
  EXPECT_EQ(NpyError(v9), "unsupported npy format version 9.0");
}

TEST(BadNpy, DataShorterOrLongerThanTheShape) {
  const std::string dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }";
  EXPECT_EQ(NpyError(RawNpy(dict, k12Floats.substr(0, 44))),
            "truncated data (shape (3, 4) of '<f4' needs 48 bytes, have 44)");
  EXPECT_EQ(NpyError(RawNpy(dict, k12Floats + "abcd")),
            "data longer than the header says (shape (3, 4) of '<f4' needs 48 bytes, have 52)");
  // The header lies about the dtype: 12 doubles need twice the bytes.
  EXPECT_EQ(NpyError(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 4), }", k12Floats)),
            "truncated data (shape (3, 4) of '<f8' needs 96 bytes, have 48)");
}

TEST(BadNpy, EnormousShapesAreRefusedBeforeAllocating) {
  EXPECT_EQ(NpyError(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (100000000000,), }", "")),
            "truncated data (shape (100000000000,) of '<f8' needs 800000000000 bytes, have 0)");
  EXPECT_THAT(NpyError(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }", "")),
              HasSubstr("is impossibly large"));
  EXPECT_THAT(NpyError(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (2305843009213693952,), }", "")),
              HasSubstr("is impossibly large"));
  EXPECT_THAT(NpyError(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,), }", "")),
              StartsWith("malformed npy header (integer too large"));
  // A 0-element array with a huge other axis is fine and empty.
  const NpyArray empty = ParseNpy(RawNpy("{'descr': '<f8', 'fortran_order': False, 'shape': (0, 9999999999), }", ""), "x");
  EXPECT_EQ(empty.numel(), 0);
}

TEST(BadNpy, MalformedHeaderDict) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4) ", "expected ',' or '}'"},
      {"{'descr': '<f4', 'shape': (3, 4), }", "missing 'fortran_order'"},
      {"{'fortran_order': False, 'shape': (3, 4), }", "missing 'descr'"},
      {"{'descr': '<f4', 'fortran_order': False, }", "missing 'shape'"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), 'x': 1, }", "unexpected key 'x'"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': [3, 4], }", "'shape' is not a tuple"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (3, 'a'), }", "'shape' holds a non-integer"},
      {"{'descr': '<f4', 'fortran_order': 0, 'shape': (3, 4), }", "'fortran_order' is not True or False"},
      {"{'descr': 4, 'fortran_order': False, 'shape': (3, 4), }", "'descr' is not a string"},
      {"{'descr': '<f4, 'fortran_order': False, 'shape': (3, 4), }", "expected ',' or '}'"},
      {"{'descr' '<f4', 'fortran_order': False, 'shape': (3, 4), }", "expected ':'"},
      {"['descr', '<f4']", "expected '{'"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), } junk", "text after the closing '}'"},
  };
  for (const auto& [dict, problem] : cases) {
    const std::string message = NpyError(RawNpy(dict, k12Floats));
    EXPECT_THAT(message, StartsWith("malformed npy header (")) << dict;
    EXPECT_THAT(message, HasSubstr(problem)) << dict;
  }
}

TEST(BadNpy, UnsupportedDtypes) {
  for (const std::string descr : {"|i1", "<i2", "<f2", "<c16", "<M8[ns]", "<U0"}) {
    EXPECT_THAT(NpyError(RawNpy("{'descr': '" + descr + "', 'fortran_order': False, 'shape': (3,), }", "")),
                StartsWith("unsupported dtype '" + descr + "'"));
  }
  EXPECT_EQ(NpyError(RawNpy("{'descr': [('a', '<f4')], 'fortran_order': False, 'shape': (3,), }", "")),
            "unsupported dtype (structured array)");
  EXPECT_THAT(NpyError(RawNpy("{'descr': '<U2', 'fortran_order': False, 'shape': (2,), }", std::string(16, 'a'))),
              StartsWith("unsupported string array of shape (2,)"));
}

TEST(BadNpy, Python2StyleHeaderIsAccepted) {
  const NpyArray a = ParseNpy(RawNpy("{'descr': '<f4', 'fortran_order': False, 'shape': (3L, 4L), }", k12Floats), "x");
  EXPECT_EQ(a.shape, (std::vector<int64_t>{3, 4}));
}

// '|O' arrays hold a pickle; only one str (or bytes) is understood.
std::string ObjectNpy(const std::string& pickle) {
  return RawNpy("{'descr': '|O', 'fortran_order': False, 'shape': (), }", pickle);
}

TEST(BadNpy, PickledObjects) {
  EXPECT_EQ(ParseNpy(ObjectNpy(std::string("\x80\x03X\x04\0\0\0male.", 12)), "x").text, "male");
  EXPECT_EQ(NpyError(ObjectNpy("\x80\x03K\x05.")),
            "unsupported object array: the pickle is not a numpy array of str");
  EXPECT_EQ(NpyError(ObjectNpy("\x80\x03I5\n.")), "unsupported object array: pickle opcode 0x49 is not supported");
  EXPECT_EQ(NpyError(ObjectNpy(std::string("\x80\x03X\x10\0\0\0ab", 9))), "corrupt pickle in object array (truncated)");
  EXPECT_EQ(NpyError(ObjectNpy("\x80\x03")), "corrupt pickle in object array (ends before STOP)");
  EXPECT_EQ(NpyError(ObjectNpy("\x80\x03t.")), "corrupt pickle in object array (no MARK)");
  EXPECT_THAT(NpyError(RawNpy("{'descr': '|O', 'fortran_order': False, 'shape': (2,), }", ".")),
              StartsWith("unsupported object array of shape (2,)"));
  // Found by fuzz/pickled_string_fuzzer (a leak): a list appended to itself (EMPTY_LIST,
  // BINPUT 0, BINGET 0, APPEND) and an object whose BUILD state is itself are refused, and
  // their values freed (the sanitizer build checks the latter).
  EXPECT_EQ(NpyError(ObjectNpy(std::string("\x80\x03]q\0h\0a.", 9))),
            "unsupported object array: the pickle is not a numpy array of str");
  EXPECT_EQ(NpyError(ObjectNpy(std::string("\x80\x03Nq\0h\0b.", 9))),
            "unsupported object array: the pickle is not a numpy array of str");
  // Found by fuzz/npy_fuzzer (a round trip that changed the text): a pickled str ending in NULs
  // reads without them, as the '<U' array it is written back as holds it.
  const NpyArray nul = ParseNpy(ObjectNpy(std::string("\x80\x03X\x07\0\0\0ma\nle\0\0.", 15)), "x");
  EXPECT_EQ(nul.text, "ma\nle");
  EXPECT_EQ(ParseNpy(SerializeNpy(nul), "x").text, nul.text);
}

// A one-entry zip "x.npy" (stored unless told) of a valid 3x4 float array.
std::string GoodZip(bool compress = false) {
  NpyArray a = NpyArray::FromTensor(torch::arange(12, torch::kFloat).reshape({3, 4}));
  ZipWriteOptions options;
  options.compress = compress;
  return BuildZipArchive({{"x.npy", SerializeNpy(a)}}, options);
}
constexpr size_t kData = 30 + 5;  // offsets in GoodZip()
size_t CentralAt(const std::string& zip) { return zip.size() - 22 - 46 - 5; }

TEST(BadNpz, NotAZip) {
  EXPECT_EQ(NpzError("hello, world; this is certainly no zip archive"),
            "not a zip archive (no end-of-central-directory record)");
  EXPECT_EQ(NpzError(testing::ReadBytes(testing::NpyFixture("f4.npy"))), "not a zip archive (this is a .npy file)");
  EXPECT_EQ(NpzError(GoodZip().substr(0, 100)), "truncated zip archive (no end-of-central-directory record)");
}

TEST(BadNpz, CrcMismatch) {
  std::string zip = GoodZip();
  zip[kData + 130] ^= 1;  // a data byte of the float array
  EXPECT_THAT(NpzError(zip), StartsWith("entry 'x.npy' fails its CRC-32 check (recorded "));
}

TEST(BadNpz, UnsupportedCompressionMethod) {
  std::string zip = GoodZip();
  Store<uint16_t>(zip, 8, 12);                   // local header
  Store<uint16_t>(zip, CentralAt(zip) + 10, 12);  // central directory
  EXPECT_EQ(NpzError(zip), "entry 'x.npy' uses unsupported compression method 12 (only 0 stored and 8 deflate)");
}

TEST(BadNpz, EntryRunsPastTheEnd) {
  std::string zip = GoodZip();
  Store<uint32_t>(zip, CentralAt(zip) + 20, 100000);
  Store<uint32_t>(zip, CentralAt(zip) + 24, 100000);
  EXPECT_THAT(NpzError(zip), StartsWith("entry 'x.npy' is truncated (needs 100000 bytes at offset 35"));
}

TEST(BadNpz, EntryNpyIsBrokenNamesTheKey) {
  const std::string npy = RawNpy("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 4), }", "");
  ZipWriteOptions stored;
  stored.compress = false;
  EXPECT_EQ(NpzError(BuildZipArchive({{"poses.npy", npy}}, stored)),
            "key 'poses': truncated data (shape (3, 4) of '<f4' needs 48 bytes, have 0)");
}

TEST(BadNpz, DeflatedSizesThatLie) {
  const std::string zip = GoodZip(true);
  const size_t cd = CentralAt(zip);
  const uint32_t real = testing::Load<uint32_t>(zip, cd + 24);
  std::string longer = zip, shorter = zip, absurd = zip, garbage = zip;
  Store<uint32_t>(longer, cd + 24, real + 10);
  EXPECT_EQ(NpzError(longer), "entry 'x.npy' inflates to " + std::to_string(real) + " bytes, declared " +
                                  std::to_string(real + 10));
  std::string cut = zip;  // the compressed size says the stream ends early
  Store<uint32_t>(cut, cd + 20, testing::Load<uint32_t>(zip, cd + 20) - 10);
  EXPECT_THAT(NpzError(cut), StartsWith("entry 'x.npy' is truncated (deflate stream ends after"));
  Store<uint32_t>(shorter, cd + 24, real - 10);
  EXPECT_THAT(NpzError(shorter), StartsWith("entry 'x.npy' inflates to more than its declared"));
  Store<uint32_t>(absurd, cd + 24, 0xFFFFFFF0u);
  EXPECT_THAT(NpzError(absurd), HasSubstr("bytes, impossible from"));
  for (size_t i = kData; i < kData + 20; ++i) garbage[i] = '\xff';
  EXPECT_THAT(NpzError(garbage), StartsWith("entry 'x.npy' has corrupt deflate data (zlib: "));
}

TEST(BadNpz, Zip64EndRecordMissing) {
  std::string zip = GoodZip();
  Store<uint32_t>(zip, zip.size() - 22 + 16, 0xFFFFFFFFu);
  EXPECT_EQ(NpzError(zip), "zip64 end-of-central-directory locator missing");
}

TEST(BadNpz, LocalHeaderMissing) {
  std::string zip = GoodZip();
  zip[0] = 'X';
  EXPECT_EQ(NpzError(zip), "entry 'x.npy' has no local header where the central directory says");
}

}  // namespace
}  // namespace mdvae

namespace mdvae {
namespace {
// SMPL conversions often store faces/kintree_table as uint32 (with the
// 4294967295 sentinel): such arrays load, widened to int64.
TEST(NpyUnsignedWidening, Uint32AndUint64BecomeInt64) {
  std::string u4;
  for (uint32_t v : {0u, 7u, 4294967295u}) u4.append(reinterpret_cast<const char*>(&v), 4);
  const NpyArray a = ParseNpy(RawNpy("{'descr': '<u4', 'fortran_order': False, 'shape': (3,), }", u4), "u4");
  ASSERT_EQ(a.dtype, DType::kInt64);
  const torch::Tensor t = a.ToTensor();
  EXPECT_EQ(t[0].item<int64_t>(), 0);
  EXPECT_EQ(t[1].item<int64_t>(), 7);
  EXPECT_EQ(t[2].item<int64_t>(), 4294967295LL);
  std::string u8(8, '\xff');
  EXPECT_THAT(testing::ErrorOf([&] {
                ParseNpy(RawNpy("{'descr': '<u8', 'fortran_order': False, 'shape': (1,), }", u8), "u8");
              }),
              ::testing::HasSubstr("u8: uint64 value 18446744073709551615 does not fit int64"));
}
}  // namespace
}  // namespace mdvae
