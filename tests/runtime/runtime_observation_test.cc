// The runtime's observation reader and preparation against denoise/observation.h's: the same
// one-line message for every kind of bad file, and the same prepared joints and mask (the
// preparation is one function, PrepareObservationFrames, which both call).
#include <gtest/gtest.h>

#include "denoise/observation.h"
#include "io_torch/npy_tensor.h"
#include "runtime/observation_arrays.h"
#include "runtime/observation_rows.h"
#include "test_support.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

std::string WriteCase(const std::string& name, const std::function<void(Npz*)>& edit) {
  Npz npz;
  npz.Set("joints", torch::rand({6, 22, 3}, torch::kFloat64));
  npz.Set("mask", torch::ones({6, 22}, torch::kUInt8));
  npz.Set("fps", torch::tensor(30.0, torch::kFloat64));
  edit(&npz);
  const std::string path = testing::TempDir() + "/" + name + ".npz";
  WriteNpz(path, npz);
  return path;
}

TEST(RuntimeObservation, BadFilesGetTheLibTorchReadersMessages) {
  const std::vector<std::string> paths = {
      WriteCase("joints_2d", [](Npz* n) { n->Set("joints", torch::zeros({6, 66}, torch::kFloat64)); }),
      WriteCase("no_frames", [](Npz* n) {
        n->Set("joints", torch::zeros({0, 22, 3}, torch::kFloat64));
        n->Set("mask", torch::zeros({0, 22}, torch::kUInt8));
      }),
      WriteCase("mask_shape", [](Npz* n) { n->Set("mask", torch::ones({6, 21}, torch::kUInt8)); }),
      WriteCase("no_fps", [](Npz* n) {
        Npz copy;
        copy.Set("joints", n->Get("joints"));
        *n = copy;
      }),
      WriteCase("zero_fps", [](Npz* n) { n->Set("fps", torch::tensor(0.0, torch::kFloat64)); }),
      WriteCase("far", [](Npz* n) { n->Set("joints", torch::full({6, 22, 3}, 2000.0, torch::kFloat64)); }),
      WriteCase("betas", [](Npz* n) { n->Set("betas", torch::full({10}, 11.0, torch::kFloat64)); }),
      WriteCase("text_joints", [](Npz* n) { n->Set("joints", NpyArray::FromString("oops")); }),
  };
  for (const std::string& path : paths) {
    const std::string want = ErrorOf([&] { ReadObservation(path); });
    EXPECT_FALSE(want.empty()) << path;
    EXPECT_EQ(ErrorOf([&] { ReadObservationArrays(path); }), want) << path;
  }
}

TEST(RuntimeObservation, PreparationMatchesWithGapsAndAJointNeverSeen) {
  torch::manual_seed(4);
  Observation obs;
  obs.joints = torch::randn({9, 22, 3}, torch::kFloat64);
  obs.mask = torch::rand({9, 22}) > 0.3;
  obs.mask.select(1, 5).fill_(false);  // joint 5 never observed
  obs.joints[4][7][1] = NAN;           // a non-finite entry is missing too
  ObservationArrays arrays;
  arrays.frames = 9;
  arrays.joints.assign(obs.joints.data_ptr<double>(), obs.joints.data_ptr<double>() + obs.joints.numel());
  const torch::Tensor m = obs.mask.to(torch::kUInt8).contiguous();
  arrays.mask.assign(m.data_ptr<uint8_t>(), m.data_ptr<uint8_t>() + m.numel());
  const Observation want = PrepareObservation(obs, "clip");
  const ObservationArrays got = PrepareObservationArrays(arrays, "clip");
  EXPECT_TRUE(torch::equal(want.joints.reshape({-1}),
                           torch::from_blob(const_cast<double*>(got.joints.data()), {9 * 66}, torch::kFloat64)));
  for (int64_t i = 0; i < 9 * 22; ++i) EXPECT_EQ(want.mask.reshape({-1})[i].item<bool>(), got.mask[i] != 0) << i;
  arrays.mask.assign(arrays.mask.size(), 0);
  EXPECT_EQ(ErrorOf([&] { PrepareObservationArrays(arrays, "clip"); }), "clip: no observed joint in 9 frames");
}

// A file read by ranges of frames gives the rows of the whole file's arrays; a coordinate
// beyond reach is named by its frame in the whole clip, as ReadObservationArrays names it.
TEST(RuntimeObservation, RowsOfAFileAreTheWholeFilesRows) {
  torch::manual_seed(5);
  Npz npz;
  npz.Set("joints", torch::randn({50, 22, 3}, torch::kFloat64));
  npz.Set("mask", (torch::rand({50, 22}) > 0.2).to(torch::kBool));
  npz.Set("fps", torch::tensor(60.0, torch::kFloat64));
  npz.Set("betas", torch::full({4}, 0.5, torch::kFloat64));
  npz.Set("protocol", NpyArray::FromString("estimator"));
  const std::string path = testing::TempDir() + "/rows.npz";
  WriteNpz(path, npz, /*compress=*/false);
  const ObservationArrays whole = ReadObservationArrays(path);
  const ObservationRows file = ObservationRows::Open(path);
  const ObservationRows memory(whole, "in memory");
  EXPECT_EQ(file.num_frames(), 50);
  EXPECT_EQ(file.fps(), 60.0);
  EXPECT_EQ(file.protocol(), "estimator");
  EXPECT_EQ(file.betas(), whole.betas);
  for (const ObservationRows* source : {&file, &memory}) {
    const ObservationArrays part = source->Frames(10, 23);
    EXPECT_EQ(part.frames, 13);
    EXPECT_EQ(part.joints, std::vector<double>(whole.joints.begin() + 10 * 66, whole.joints.begin() + 23 * 66));
    EXPECT_EQ(part.mask, std::vector<char>(whole.mask.begin() + 10 * 22, whole.mask.begin() + 23 * 22));
    EXPECT_EQ(part.fps, 60.0);
    EXPECT_EQ(part.betas, whole.betas);
  }
  EXPECT_EQ(ErrorOf([&] { memory.Frames(40, 51); }), "in memory: frames [40, 51) outside its 50 frames");
  torch::Tensor far = npz.Tensor("joints");
  far[40][3][1] = 5000.0;
  npz.Set("joints", far);
  WriteNpz(path, npz, /*compress=*/false);
  const ObservationRows late = ObservationRows::Open(path);
  EXPECT_NO_THROW(late.Frames(0, 40));
  EXPECT_EQ(ErrorOf([&] { late.Frames(30, 50); }), ErrorOf([&] { ReadObservationArrays(path); }));
}

}  // namespace
}  // namespace mdvae
