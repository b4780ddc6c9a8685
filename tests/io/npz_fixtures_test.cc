// Reads the .npz archives numpy wrote: np.savez (stored, zip64 extras in the
// local headers only), np.savez_compressed (deflate), a pickled-object gender,
// a real zip64 archive, and one with an entry of an unsupported dtype.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_torch/npy_tensor.h"
#include "io_test_helpers.h"

namespace mdvae {
namespace {

using ::testing::HasSubstr;
using testing::NpyFixture;

// The formulas of make_numpy_fixtures.py's amass_arrays().
void ExpectAmassValues(const Npz& npz) {
  EXPECT_EQ(npz.Keys(), (std::vector<std::string>{"poses", "trans", "betas", "gender", "mocap_framerate"}));
  const torch::Tensor poses = npz.Tensor("poses");
  ASSERT_EQ(poses.sizes(), (std::vector<int64_t>{4, 156}));
  ASSERT_EQ(poses.scalar_type(), torch::kDouble);
  const auto p = poses.accessor<double, 2>();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 156; ++j) ASSERT_EQ(p[i][j], (156 * i + j) / 100.0) << i << "," << j;
  }
  const torch::Tensor trans = npz.Tensor("trans");
  ASSERT_EQ(trans.sizes(), (std::vector<int64_t>{4, 3}));
  for (int i = 0; i < 12; ++i) EXPECT_EQ(trans.view({-1})[i].item<double>(), i / 10.0);
  const torch::Tensor betas = npz.Tensor("betas");
  ASSERT_EQ(betas.sizes(), (std::vector<int64_t>{16}));
  for (int b = 0; b < 16; ++b) EXPECT_EQ(betas[b].item<double>(), b / 16.0 - 0.5);
  EXPECT_EQ(npz.Get("gender").text, "female");
  EXPECT_EQ(npz.Get("mocap_framerate").ScalarAsDouble("mocap_framerate"), 120.0);
}

TEST(NpzFixtures, SavezStored) {
  const Npz npz = ReadNpz(NpyFixture("amass_savez.npz"));
  EXPECT_EQ(npz.path(), NpyFixture("amass_savez.npz"));
  ExpectAmassValues(npz);
}

TEST(NpzFixtures, SavezCompressed) { ExpectAmassValues(ReadNpz(NpyFixture("amass_savez_compressed.npz"))); }

TEST(NpzFixtures, PickledObjectGender) {
  const Npz npz = ReadNpz(NpyFixture("amass_object_gender.npz"));
  EXPECT_EQ(npz.Get("gender").dtype, DType::kUnicode);
  ExpectAmassValues(npz);
}

TEST(NpzFixtures, RealZip64) {
  const Npz npz = ReadNpz(NpyFixture("zip64.npz"));
  const torch::Tensor a = npz.Tensor("a"), b = npz.Tensor("b");
  EXPECT_TRUE(torch::equal(a, torch::arange(5, torch::kDouble) * 0.25));
  EXPECT_TRUE(torch::equal(b, torch::arange(4, torch::kLong) - 2));
}

TEST(NpzFixtures, UnsupportedEntryIsDeferredToGet) {
  const std::string path = NpyFixture("mixed_unsupported.npz");
  const Npz npz = ReadNpz(path);
  EXPECT_TRUE(npz.Has("good"));
  EXPECT_TRUE(npz.Has("small"));
  EXPECT_TRUE(torch::equal(npz.Tensor("good"), torch::arange(3, torch::kFloat)));
  EXPECT_EQ(testing::ErrorOf([&] { npz.Get("small"); }).rfind(path + ": key 'small': unsupported dtype '<i2'", 0),
            0u);
  // Written back unchanged: the copy still holds numpy's '<i2' bytes.
  const std::string copy = testing::TempDir() + "/copy.npz";
  WriteNpz(copy, npz, false);
  const Npz again = ReadNpz(copy);
  EXPECT_THAT(testing::ErrorOf([&] { again.Get("small"); }), HasSubstr(copy + ": key 'small': unsupported dtype"));
  EXPECT_TRUE(torch::equal(again.Tensor("good"), torch::arange(3, torch::kFloat)));
}

TEST(NpzFixtures, MissingKeyAndStringAsTensor) {
  const std::string path = NpyFixture("amass_savez.npz");
  const Npz npz = ReadNpz(path);
  EXPECT_FALSE(npz.Has("dmpls"));
  EXPECT_EQ(testing::ErrorOf([&] { npz.Get("dmpls"); }), path + ": missing key 'dmpls'");
  EXPECT_EQ(testing::ErrorOf([&] { npz.Tensor("gender"); }),
            path + ": key 'gender' holds the string 'female', not a numeric array");
  EXPECT_THAT(testing::ErrorOf([&] { npz.Get("poses").ScalarAsDouble("poses in x.npz"); }),
              HasSubstr("poses in x.npz: expected a scalar, found an array of shape (4, 156)"));
}

}  // namespace
}  // namespace mdvae
