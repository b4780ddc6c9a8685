// The batched regression path (Denoise over many clips or observations) against a plain
// per-clip, per-window reference written from the public pieces the way the one-clip
// regression was first written (one forward per clip, windows mapped to the world one by one).
#include <gtest/gtest.h>

#include "common/error.h"
#include "denoise/denoise_test_util.h"
#include "denoise/denoise.h"
#include "config/inference_options.h"
#include "denoise/state_joints.h"
#include "denoise/temporal_fusion.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/variance_fusion.h"
#include "motion/windows.h"
#include "test_support.h"

namespace mdvae {
namespace {

using namespace denoise_test;

torch::Tensor ToWorld(const torch::Tensor& cm, const ClipWindows& w) {
  std::vector<torch::Tensor> out;
  for (size_t k = 0; k < w.starts.size(); ++k) {
    out.push_back(TransformPoints(w.transforms[k].Inverse(),
                                  cm[k].to(torch::kFloat64).reshape({w.length, 22, 3}) / 100.0));
  }
  return torch::stack(out);
}

DenoiseResult ReferenceDenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                                   int64_t stride) {
  torch::NoGradGuard no_grad;
  model->eval();
  const int64_t n = clip.num_frames();
  const ClipWindows w = MakeClipWindows(clip, model->config().window, stride, true);
  const DenoiserOutput out = model->Forward(w.batch, false);
  const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);
  const auto m = StateJointsCm(body, x, w.batch.betas);
  const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);
  const auto fused = FuseEstimate(m, w.batch.y, w.batch.mask, v, 1.0);
  DenoiseResult r;
  r.joints = StitchWindows(ToWorld(fused, w), w.starts, n);
  r.decoded_joints = StitchWindows(ToWorld(m, w), w.starts, n);
  r.noise_variance =
      StitchWindows(v.reshape({-1, w.length, 22, 3}).mean(-1).to(torch::kFloat64), w.starts, n) / 1e4;
  const UnpackedState u = UnpackState(StitchStateWindows(x.to(torch::kFloat64), w.starts, w.transforms, n));
  r.motion.root_orient = u.root_orient;
  r.motion.pose_body = u.pose_body;
  r.motion.trans = u.trans;
  return r;
}

void ExpectSameResult(const DenoiseResult& a, const DenoiseResult& b, const std::string& what) {
  const auto close = [](const torch::Tensor& x, const torch::Tensor& y) {
    return x.sizes() == y.sizes() && torch::allclose(x.to(torch::kFloat64), y.to(torch::kFloat64), 1e-4, 1e-6);
  };
  EXPECT_TRUE(close(a.joints, b.joints)) << what;
  EXPECT_TRUE(close(a.decoded_joints, b.decoded_joints)) << what;
  EXPECT_TRUE(close(a.noise_variance, b.noise_variance)) << what;
  // The decoder's parameters (ReferenceDenoiseClip has no export fit: its `motion` is them).
  const auto decoded = [](const DenoiseResult& r) -> const MotionSequence& {
    return r.decoded_motion.root_orient.defined() ? r.decoded_motion : r.motion;
  };
  EXPECT_TRUE(close(decoded(a).root_orient, decoded(b).root_orient)) << what;
  EXPECT_TRUE(close(decoded(a).pose_body, decoded(b).pose_body)) << what;
  EXPECT_TRUE(close(decoded(a).trans, decoded(b).trans)) << what;
  if (a.motion_joints.defined() && b.motion_joints.defined()) {
    EXPECT_TRUE(torch::allclose(a.motion_joints, b.motion_joints, 1e-4, 1e-5)) << what;
  }
}

Observation WithBetas(Observation o, double value) {
  o.betas = torch::full({4}, value, torch::kFloat64);
  return o;
}

TEST(DenoiseBatch, ManyClipsMatchTheReferenceOneByOne) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  // Lengths: several windows, exactly one window (7 = T+1) and shorter than a window (a
  // window length of its own); different betas per clip.
  std::vector<ObservationClip> clips;
  int k = 0;
  for (int64_t n : {20, 7, 5, 13}) {
    const Observation obs = WithBetas(NoisyJointObservation(SyntheticMotion(n, 30.0, 0.3 * k), body, 0.02, k), 0.1 * k);
    clips.push_back(ClipFromObservation(obs, body, "clip" + std::to_string(k++)));
  }
  DenoiseOptions options;
  options.stride = 3;
  options.batch_size = 4;  // several forward passes, split across clip boundaries
  const std::vector<DenoiseResult> batched = Denoise(model, body, clips, options);
  ASSERT_EQ(batched.size(), clips.size());
  for (size_t c = 0; c < clips.size(); ++c) {
    const DenoiseResult ref = ReferenceDenoiseClip(model, body, clips[c], options.stride);
    ExpectSameResult(batched[c], ref, clips[c].name);
    EXPECT_EQ(batched[c].joints.size(0), clips[c].num_frames());
    ExpectSameResult(Denoise(model, body, clips[c], options), ref, clips[c].name + " alone");
  }
}

TEST(DenoiseBatch, ObservationBatchEqualsOneByOneAtAnyRate) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  std::vector<Observation> obs{NoisyJointObservation(SyntheticMotion(16), body, 0.02, 1),
                               NoisyJointObservation(SyntheticMotion(25, 60.0), body, 0.02, 2)};
  obs[1].mask[4][7] = false;
  DenoiseOptions options;
  options.stride = 3;
  const std::vector<DenoiseResult> batched = Denoise(model, body, obs, {"a.npz", "b.npz"}, options);
  ASSERT_EQ(batched.size(), 2u);
  for (size_t k = 0; k < obs.size(); ++k) {
    const DenoiseResult one = Denoise(model, body, obs[k], "x.npz", options);
    ExpectSameResult(batched[k], one, "observation " + std::to_string(k));
    EXPECT_TRUE(torch::equal(batched[k].mask, one.mask));
    EXPECT_EQ(batched[k].joints.size(0), obs[k].num_frames());
  }
  EXPECT_FALSE(batched[1].mask[4][7].item<bool>());
}

TEST(DenoiseBatch, TemporalFusionReplacesTheFusedJointsOnly) {
  // Fusion widths in the inference settings switch the output's joints to TemporalFusion of
  // the stitched decoded joints and the clip's observation; everything else is as with the
  // per-frame fusion. The model's own settings are not touched.
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  Observation obs = NoisyJointObservation(SyntheticMotion(20), body, 0.02, 3);
  obs.mask[6][3] = false;
  const ObservationClip clip = ClipFromObservation(obs, body, "clip.npz");
  DenoiseOptions options;
  options.stride = 3;
  const DenoiseResult per_frame = Denoise(model, body, clip, options);
  InferenceOptions inference = InferenceOptionsOf(model->config());
  inference.fusion_observation_sigma_frames = 2.0;
  inference.fusion_decoder_sigma_frames = 1.0;
  options.inference = inference;
  const DenoiseResult temporal = Denoise(model, body, clip, options);
  EXPECT_EQ(model->config().fusion_observation_sigma_frames, 0.0);
  EXPECT_LT((temporal.decoded_joints - per_frame.decoded_joints).abs().max().item<double>(), 1e-9);
  EXPECT_LT((temporal.noise_variance - per_frame.noise_variance).abs().max().item<double>(), 1e-12);
  const auto expected = TemporalFusion(temporal.decoded_joints, clip.joints, clip.mask, temporal.noise_variance,
                                       FusionOptionsOf(inference));
  EXPECT_LT((temporal.joints - expected).abs().max().item<double>(), 1e-12);
  EXPECT_GT((temporal.joints - per_frame.joints).abs().max().item<double>(), 1e-4);
}

TEST(DenoiseBatch, NamesMustMatchObservations) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  const std::vector<Observation> obs{NoisyJointObservation(SyntheticMotion(8), body, 0.02)};
  EXPECT_EQ(testing::ErrorOf([&] { Denoise(model, body, obs, {}, DenoiseOptions()); }),
            "denoise: 1 observations but 0 names");
}

TEST(DenoiseBatch, AnUnusableClipAmongGoodOnesNamesItself) {
  // Clips are prepared on worker threads: the error must still arrive whole.
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  std::vector<Observation> obs;
  for (int k = 0; k < 4; ++k) obs.push_back(NoisyJointObservation(SyntheticMotion(10), body, 0.02, k));
  obs[2].joints.fill_(NAN);
  EXPECT_EQ(testing::ErrorOf([&] { Denoise(model, body, obs, {"a", "b", "c.npz", "d"}, DenoiseOptions()); }),
            "c.npz: no observed joint in 10 frames");
  // Split over worker threads: the same error, whichever worker holds the clip.
  DenoiseOptions options;
  options.stride = 3;
  options.workers = 3;
  EXPECT_EQ(testing::ErrorOf([&] { Denoise(model, body, obs, {"a", "b", "c.npz", "d"}, options); }),
            "c.npz: no observed joint in 10 frames");
}

TEST(DenoiseBatch, WorkersGiveTheSameResultsInTheSameOrder) {
  const BodyModel body = TinyBody();
  MotionDenoiser model = TinyDenoiser();
  std::vector<Observation> obs;
  std::vector<std::string> names;
  for (int k = 0; k < 5; ++k) {
    obs.push_back(NoisyJointObservation(SyntheticMotion(8 + 5 * k), body, 0.02, k));
    names.push_back("clip" + std::to_string(k));
  }
  DenoiseOptions options;
  options.stride = 3;
  const std::vector<DenoiseResult> one = Denoise(model, body, obs, names, options);
  for (int64_t workers : {2, 3, 8}) {
    options.workers = workers;
    const std::vector<DenoiseResult> split = Denoise(model, body, obs, names, options);
    ASSERT_EQ(split.size(), obs.size());
    for (size_t k = 0; k < obs.size(); ++k) {
      ExpectSameResult(split[k], one[k], names[k] + " with " + std::to_string(workers) + " workers");
    }
  }
}

}  // namespace
}  // namespace mdvae
