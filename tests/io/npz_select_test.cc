#include "io/npz_select.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mdvae
