#include "io/npz_select.h"

#include <gtest/gtest.h>

#include <cstring>

#include "common/mapped_file.h"

#include "common/atomic_file.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae {
namespace {

std::string WriteThreeArrays() {
  Npz npz;
  npz.Set("a", torch::arange(12, torch::kFloat64).reshape({3, 4}));
  npz.Set("b", torch::arange(5, torch::kInt64));
  npz.Set("c", torch::ones({2, 2}, torch::kFloat32));
  const std::string path = testing::TempDir() + "/three.npz";
  WriteNpz(path, npz);
  return path;
}

TEST(NpzSelect, ReadsOnlyTheWantedKeysOnAnyThreadsAndListsTheRest) {
  const std::string path = WriteThreeArrays();
  const Npz all = ReadNpz(path);
  for (int threads : {1, 2, 3}) {
    NpzReadOptions options;
    options.wanted = [](const std::string& key) { return key != "b"; };
    options.threads = threads;
    std::vector<std::string> skipped;
    const Npz some = ReadNpzSelected(path, options, &skipped);
    EXPECT_EQ(some.Keys(), (std::vector<std::string>{"a", "c"})) << threads;
    EXPECT_EQ(skipped, std::vector<std::string>{"b"}) << threads;
    EXPECT_TRUE(torch::equal(some.Tensor("a"), all.Tensor("a")));
    EXPECT_TRUE(torch::equal(some.Tensor("c"), all.Tensor("c")));
  }
}

TEST(NpzSelect, AWantedEntryThatFailsItsCheckIsReportedAsReadNpzReportsIt) {
  const std::string path = WriteThreeArrays();
  std::string bytes = ReadFileToString(path);
  // Flip a byte in the middle of the archive's data (the entries come first).
  bytes[bytes.size() / 4] = static_cast<char>(bytes[bytes.size() / 4] ^ 0x5a);
  const std::string bad = testing::TempDir() + "/bad.npz";
  WriteFileAtomically(bad, bytes);
  const std::string want = testing::ErrorOf([&] { ReadNpz(bad); });
  ASSERT_FALSE(want.empty());
  NpzReadOptions options;
  options.threads = 2;
  EXPECT_EQ(testing::ErrorOf([&] { ReadNpzSelected(bad, options); }), want);
}


// The stored float32 arrays are viewed inside the mapping (no copy), equal to what ReadNpz
// parses; a float64 and an int64 array, and every array of a deflated file, are parsed.
TEST(NpzSelect, StoredFloat32ArraysAreViewedInTheMappingAndTheRestParsed) {
  Npz npz;
  npz.Set("w", torch::arange(15, torch::kFloat32).reshape({3, 5}) / 7);
  npz.Set("v", torch::arange(4, torch::kFloat32));
  npz.Set("d", torch::arange(6, torch::kFloat64));
  npz.Set("i", torch::arange(3, torch::kInt64));
  const std::string stored = testing::TempDir() + "/stored_views.npz";
  WriteNpz(stored, npz, /*compress=*/false);
  const Npz all = ReadNpz(stored);
  NpzReadOptions options;
  options.wanted = [](const std::string& key) { return key != "i"; };
  const NpzSelectedViews views = ReadNpzSelectedViews(stored, options);
  ASSERT_EQ(views.float32.size(), 2u);
  EXPECT_EQ(views.arrays.Keys(), std::vector<std::string>{"d"});
  const std::string_view mapped = views.file->bytes();
  for (const char* key : {"w", "v"}) {
    const NpzFloatView& view = views.float32.at(key);
    const torch::Tensor want = all.Tensor(key);
    EXPECT_EQ(view.shape, want.sizes().vec()) << key;
    const char* p = reinterpret_cast<const char*>(view.data);
    EXPECT_TRUE(p >= mapped.data() && p + want.numel() * 4 <= mapped.data() + mapped.size()) << key;
    std::vector<float> got(static_cast<size_t>(want.numel()));
    std::memcpy(got.data(), view.data, got.size() * sizeof(float));
    EXPECT_TRUE(torch::equal(torch::from_blob(got.data(), want.sizes(), torch::kFloat32), want)) << key;
  }
  EXPECT_TRUE(torch::equal(views.arrays.Tensor("d"), all.Tensor("d")));

  const std::string deflated = testing::TempDir() + "/deflated_views.npz";
  WriteNpz(deflated, npz, /*compress=*/true);
  const NpzSelectedViews parsed = ReadNpzSelectedViews(deflated, options);
  EXPECT_TRUE(parsed.float32.empty());
  EXPECT_EQ(parsed.arrays.Keys(), (std::vector<std::string>{"w", "v", "d"}));
  EXPECT_TRUE(torch::equal(parsed.arrays.Tensor("w"), all.Tensor("w")));
}

TEST(NpzSelect, AViewedEntryThatFailsItsCheckIsReportedAsReadNpzReportsIt) {
  Npz npz;
  npz.Set("w", torch::ones({64, 64}, torch::kFloat32));
  const std::string path = testing::TempDir() + "/stored_bad.npz";
  WriteNpz(path, npz, /*compress=*/false);
  std::string bytes = ReadFileToString(path);
  bytes[bytes.size() / 3] = static_cast<char>(bytes[bytes.size() / 3] ^ 0x5a);  // inside the data
  const std::string bad = testing::TempDir() + "/stored_bad_flipped.npz";
  WriteFileAtomically(bad, bytes);
  const std::string want = testing::ErrorOf([&] { ReadNpz(bad); });
  ASSERT_NE(want.find("CRC"), std::string::npos) << want;
  EXPECT_EQ(testing::ErrorOf([&] { ReadNpzSelectedViews(bad, {}); }), want);
}

}  // namespace
}  // namespace mdvae
