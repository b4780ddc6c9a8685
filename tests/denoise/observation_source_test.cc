// ObservationSource: frames read range by range from a file (stored or deflated) or sliced
// from memory are the observation's own, and a bad file is refused with ReadObservation's
// message, a coordinate beyond reach named by its frame in the whole clip.
#include "denoise/observation_source.h"

#include <gtest/gtest.h>

#include "denoise/denoise_test_util.h"
#include "io/npz.h"
#include "io_torch/npy_tensor.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;
using testing::ErrorOf;

Observation SampleObservation(int64_t n) {
  Observation obs = NoisyJointObservation(SyntheticMotion(n, 60.0), TinyBody(), 0.02, 4);
  obs.mask[7][3] = false;
  obs.joints[9][5][1] = std::nan("");
  obs.betas = torch::full({4}, 0.5, torch::kFloat64);
  return obs;
}

void ExpectSameFrames(const Observation& got, const Observation& whole, int64_t begin, int64_t end) {
  ASSERT_EQ(got.num_frames(), end - begin);
  EXPECT_TRUE(torch::equal(got.joints.isnan(), whole.joints.slice(0, begin, end).isnan()));
  EXPECT_TRUE(torch::equal(got.joints.nan_to_num(), whole.joints.slice(0, begin, end).nan_to_num()));
  EXPECT_TRUE(torch::equal(got.mask, whole.mask.slice(0, begin, end)));
  EXPECT_TRUE(torch::equal(got.betas, whole.betas));
  EXPECT_EQ(got.fps, whole.fps);
  EXPECT_EQ(got.protocol, whole.protocol);
}

TEST(ObservationSource, FramesFromAFileOrFromMemoryAreTheObservationsOwn) {
  const Observation obs = SampleObservation(50);
  for (const bool compress : {false, true}) {
    const std::string path = testing::TempDir() + "/obs.npz";
    WriteObservation(path, obs);
    WriteNpz(path, ReadNpz(path), compress);
    const Observation whole = ReadObservation(path);
    const ObservationSource file = ObservationSource::Open(path);
    EXPECT_EQ(file.num_frames(), 50);
    EXPECT_EQ(file.fps(), 60.0);
    EXPECT_EQ(file.where(), path);
    for (const auto& [b, e] : std::vector<std::pair<int64_t, int64_t>>{{0, 50}, {5, 12}, {49, 50}}) {
      ExpectSameFrames(file.Frames(b, e), whole, b, e);
    }
  }
  const ObservationSource memory(obs, "in memory");
  ExpectSameFrames(memory.Frames(5, 12), obs, 5, 12);
  EXPECT_EQ(ErrorOf([&] { memory.Frames(40, 51); }), "in memory: frames [40, 51) outside its 50 frames");
}

TEST(ObservationSource, ABadFileIsRefusedAsReadObservationRefusesIt) {
  const auto expect_same_refusal = [](const std::string& name, const std::function<void(Npz&)>& spoil) {
    const std::string path = testing::TempDir() + "/" + name + ".npz";
    WriteObservation(path, SampleObservation(30));
    Npz npz = ReadNpz(path);
    spoil(npz);
    WriteNpz(path, npz, /*compress=*/false);
    const std::string want = ErrorOf([&] { ReadObservation(path); });
    EXPECT_EQ(ErrorOf([&] { ObservationSource::Open(path); }), want) << name;
    EXPECT_NE(want.find(path), std::string::npos) << want;
  };
  expect_same_refusal("joints21", [](Npz& n) { n.Set("joints", torch::zeros({30, 21, 3}, torch::kFloat64)); });
  expect_same_refusal("mask", [](Npz& n) { n.Set("mask", torch::ones({29, 22}, torch::kUInt8)); });
  expect_same_refusal("fps", [](Npz& n) { n.Set("fps", torch::tensor(0.0, torch::kFloat64)); });
  expect_same_refusal("betas", [](Npz& n) { n.Set("betas", torch::full({4}, 20.0, torch::kFloat64)); });
  expect_same_refusal("empty", [](Npz& n) {
    n.Set("joints", torch::zeros({0, 22, 3}, torch::kFloat64));
    n.Set("mask", torch::zeros({0, 22}, torch::kUInt8));
  });

  // A coordinate beyond reach is found when its frames are read, named as the whole file names it.
  const std::string far = testing::TempDir() + "/far.npz";
  Observation obs = SampleObservation(60);
  obs.joints[40][2][0] = 2000.0;
  WriteObservation(far, obs);
  WriteNpz(far, ReadNpz(far), /*compress=*/false);
  const ObservationSource source = ObservationSource::Open(far);
  EXPECT_NO_THROW(source.Frames(0, 30));
  EXPECT_EQ(ErrorOf([&] { source.Frames(30, 60); }), ErrorOf([&] { ReadObservation(far); }));
}

}  // namespace
}  // namespace mdvae
