#include "denoise/denoise.h"

#include <gtest/gtest.h>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "io_torch/npy_tensor.h"
#include "motion/windows.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;

using testing::ErrorOf;

DenoiseOptions FastOptions() {
  DenoiseOptions o;
  o.stride = 3;
  o.ik.iterations = 5;
  return o;
}

TEST(RegressionDenoise, RoundTripWritesTheDocumentedFile) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  Observation obs = NoisyJointObservation(SyntheticMotion(15), body, 0.02);
  obs.mask[3][2] = false;
  const DenoiseResult r = Denoise(model, body, obs, "obs.npz", FastOptions());
  EXPECT_EQ(r.joints.sizes(), (std::vector<int64_t>{15, 22, 3}));
  EXPECT_EQ(r.decoded_joints.sizes(), (std::vector<int64_t>{15, 22, 3}));
  EXPECT_EQ(r.noise_variance.sizes(), (std::vector<int64_t>{15, 22}));
  EXPECT_TRUE(torch::isfinite(r.joints).all().item<bool>());
  EXPECT_TRUE((r.noise_variance > 0).all().item<bool>());
  // A missing joint takes the decoded value (no observation to fuse).
  EXPECT_TRUE(torch::allclose(r.joints[3][2], r.decoded_joints[3][2], 1e-6, 1e-9));
  EXPECT_FALSE(r.mask[3][2].item<bool>());

  const std::string path = testing::TempDir() + "/out.npz";
  WriteDenoiseResult(path, r);
  const Npz npz = ReadNpz(path);
  for (const char* key : {"poses", "trans", "betas", "mocap_framerate", "joints", "decoded_joints",
                          "noise_variance", "mask", "fps"}) {
    EXPECT_TRUE(npz.Has(key)) << key;
  }
  EXPECT_EQ(npz.Tensor("poses").size(0), 15);
  EXPECT_TRUE(torch::allclose(npz.Tensor("joints"), r.joints));
  EXPECT_FALSE(npz.Has("runtime_s"));  // not timed: no key
  DenoiseResult timed = r;
  timed.runtime_s = 0.25;
  WriteDenoiseResult(path, timed);
  EXPECT_DOUBLE_EQ(ReadNpz(path).Tensor("runtime_s").item<double>(), 0.25);
}

TEST(RegressionDenoise, WindowsAreStitchedAndFramesRateIsKept) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  const Observation obs = NoisyJointObservation(SyntheticMotion(40, 60.0), body, 0.02);  // 60 Hz
  const DenoiseResult r = Denoise(model, body, obs, "obs.npz", FastOptions());
  EXPECT_EQ(r.joints.size(0), 40);
  EXPECT_DOUBLE_EQ(r.fps, 60.0);
  EXPECT_EQ(r.motion.num_frames(), 40);

  // At 30 Hz: the stitched result is the cross-fade of the per-window results.
  const ObservationClip clip = ClipFromObservation(obs, body, "obs.npz", FastOptions().ik);
  const DenoiseResult s = Denoise(model, body, clip, FastOptions());
  const ClipWindows w = MakeClipWindows(clip, 6, 3, true);
  ASSERT_GT(w.starts.size(), 2u);
  EXPECT_EQ(ErrorOf([&] { MakeClipWindows(clip, 6, 7, true); }),
            "obs.npz: window stride 7 is longer than the model's window of 6 frames; use a stride of 1..6");
  std::vector<torch::Tensor> per_window;
  for (size_t k = 0; k < w.starts.size(); ++k) {
    ObservationClip one = clip;
    one.states = clip.states.narrow(0, w.starts[k], 7);
    one.joints = clip.joints.narrow(0, w.starts[k], 7);
    one.mask = clip.mask.narrow(0, w.starts[k], 7);
    per_window.push_back(Denoise(model, body, one, FastOptions()).decoded_joints);
  }
  const auto expected = StitchWindows(torch::stack(per_window), w.starts, clip.num_frames());
  // Batched and single-window passes differ only by float32 rounding (metres).
  EXPECT_LT((s.decoded_joints - expected).abs().max().item<double>(), 1e-4);
}

TEST(RegressionDenoise, ErrorCases) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  Observation obs = NoisyJointObservation(SyntheticMotion(10), body, 0.02);
  Observation nan = obs;
  nan.joints = torch::full_like(obs.joints, std::nan(""));
  EXPECT_EQ(ErrorOf([&] { Denoise(model, body, nan, "n.npz", FastOptions()); }),
            "n.npz: no observed joint in 10 frames");
  Observation one = obs;
  one.joints = obs.joints.narrow(0, 0, 1);
  one.mask = obs.mask.narrow(0, 0, 1);
  EXPECT_EQ(ErrorOf([&] { Denoise(model, body, one, "o.npz", FastOptions()); }),
            "o.npz: clip too short: 1 frame(s) at 30 Hz, need >= 2");
  Observation empty = obs;
  empty.joints = obs.joints.narrow(0, 0, 0);
  empty.mask = obs.mask.narrow(0, 0, 0);
  EXPECT_EQ(ErrorOf([&] { Denoise(model, body, empty, "e.npz", FastOptions()); }),
            "e.npz: empty clip (0 frames)");
  // A body with too few joints for the 22-joint state.
  BodyModel small(mdvae::testing::TwoBoneModel());
  EXPECT_EQ(ErrorOf([&] { Denoise(model, small, obs, "m.npz", FastOptions()); }),
            "m.npz: body model has 3 joints, the denoiser needs >= 22");
  DvaeConfig wrong = TinyDvaeConfig();
  wrong.state_dim = 100;
  MotionDenoiser other(MotionDvae(wrong), TinyDenoiserConfig());
  EXPECT_EQ(ErrorOf([&] { Denoise(other, body, obs, "m.npz", FastOptions()); }),
            "m.npz: model state_dim 100 does not match the body state size 201");
}

}  // namespace
}  // namespace mdvae
