// The runtime (src/runtime/, no LibTorch) against today's LibTorch path: `Denoise` with
// DenoiseMode::kRegression on the shipped model (data/models/default) and body, over the
// committed samples of both noise protocols (4 cm joint noise; the estimator protocol's
// correlated jitter, outliers and dropped joints). Every output field of the result is held
// to 1e-5 (metres, radians, m^2): the fused joints, the decoded joints and parameters, the
// noise variance, the exported parameters and their forward kinematics, and the .npz as
// written. The shipped inference settings (canonical smoothing, temporal fusion) run first;
// then the per-frame fusion with the raw canonical frames, and one call over both samples
// (windows sharing forward passes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation_source.h"
#include "io_torch/npy_tensor.h"
#include "runtime/runtime_denoise.h"
#include "smpl/body_model.h"
#include "test_support.h"

namespace mdvae {
namespace {

const std::string& ModelDir() {
  static const std::string dir = std::string(MDVAE_SOURCE_DIR) + "/data/models/default";
  return dir;
}
const std::string& BodyPath() {
  static const std::string path = std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz";
  return path;
}
std::vector<std::string> Samples() {
  const std::string dir = std::string(MDVAE_SOURCE_DIR) + "/data/samples/";
  return {dir + "dataset-1_bye_active_001_joints-gaussian.npz", dir + "dataset-1_bye_active_001_estimator.npz"};
}

// The two paths' models, loaded once for the whole suite.
struct Models {
  MotionDenoiser torch_model = LoadDenoiserFolder(ModelDir());
  BodyModel torch_body = BodyModel::Load(BodyPath());
  RuntimeModel runtime_model = LoadRuntimeModel(ModelDir());
  BodyArrays runtime_body = ReadBodyArrays(BodyPath());
};
const Models& SharedModels() {
  static const Models* models = new Models();
  return *models;
}

double MaxAbs(const torch::Tensor& want, const std::vector<double>& got, const std::string& what) {
  const torch::Tensor w = want.to(torch::kFloat64).contiguous().reshape({-1});
  EXPECT_EQ(w.numel(), static_cast<int64_t>(got.size())) << what;
  if (w.numel() != static_cast<int64_t>(got.size())) return INFINITY;
  const torch::Tensor g = torch::from_blob(const_cast<double*>(got.data()), {w.numel()}, torch::kFloat64);
  return w.numel() == 0 ? 0.0 : (w - g).abs().max().item<double>();
}

// The largest difference over every field, each also held to the tolerance by name.
double ExpectSameResult(const DenoiseResult& want, const ResultArrays& got, const std::string& name) {
  SCOPED_TRACE(name);
  constexpr double kTolerance = 1e-5;
  // The export fit's unknowns (rotations, and the shape coefficients fitted with them): the two
  // paths' fused joints differ by ~1e-6 m (float32 networks), and the Levenberg-Marquardt and
  // chord steps carry that into the fitted values about ten times larger (1.4e-5 rad on the 4-cm
  // sample with per-frame fusion; 1.0e-5 in betas on the estimator sample).
  constexpr double kFittedTolerance = 5e-5;
  EXPECT_EQ(want.joints.size(0), got.frames);
  EXPECT_EQ(want.fps, got.fps);
  const torch::Tensor mask = want.mask.to(torch::kFloat64);
  const std::vector<double> got_mask(got.mask.begin(), got.mask.end());
  EXPECT_EQ(MaxAbs(mask, got_mask, "mask"), 0.0);
  double worst = 0;
  const std::pair<const char*, double> fields[] = {
      {"joints", MaxAbs(want.joints, got.joints, "joints")},
      {"decoded_joints", MaxAbs(want.decoded_joints, got.decoded_joints, "decoded_joints")},
      {"noise_variance", MaxAbs(want.noise_variance, got.noise_variance, "noise_variance")},
      {"motion.root_orient", MaxAbs(want.motion.root_orient, got.motion.root_orient, "root_orient")},
      {"motion.pose_body", MaxAbs(want.motion.pose_body, got.motion.pose_body, "pose_body")},
      {"motion.trans", MaxAbs(want.motion.trans, got.motion.trans, "trans")},
      {"motion.betas", MaxAbs(want.motion.betas, got.motion.betas, "betas")},
      {"motion_joints", MaxAbs(want.motion_joints, got.motion_joints, "motion_joints")},
      {"decoded.root_orient", MaxAbs(want.decoded_motion.root_orient, got.decoded_motion.root_orient, "d.root")},
      {"decoded.pose_body", MaxAbs(want.decoded_motion.pose_body, got.decoded_motion.pose_body, "d.pose_body")},
      {"decoded.trans", MaxAbs(want.decoded_motion.trans, got.decoded_motion.trans, "d.trans")},
      {"decoded.betas", MaxAbs(want.decoded_motion.betas, got.decoded_motion.betas, "d.betas")},
  };
  for (const auto& [field, diff] : fields) {
    const std::string f = field;
    const bool fitted = f == "motion.root_orient" || f == "motion.pose_body" || f == "motion.betas";
    EXPECT_LT(diff, fitted ? kFittedTolerance : kTolerance) << field;
    worst = std::max(worst, diff);
  }
  std::cout << "[ runtime  ] " << name << ": max |runtime - LibTorch| = " << worst << "\n";
  return worst;
}

DenoiseOptions TorchOptions(const std::optional<InferenceOptions>& inference) {
  DenoiseOptions o;
  o.mode = DenoiseMode::kRegression;
  o.inference = inference;
  return o;
}

RuntimeDenoiseOptions RuntimeOptions(const std::optional<InferenceOptions>& inference) {
  RuntimeDenoiseOptions o;
  o.inference = inference;
  return o;
}

TEST(RuntimeEquivalence, EverySampleAndProtocolMatchesTheLibTorchPathWithTheShippedSettings) {
  const Models& m = SharedModels();
  for (const std::string& path : Samples()) {
    const DenoiseResult want =
        Denoise(m.torch_model, m.torch_body, ReadObservation(path), path, TorchOptions(std::nullopt));
    const ResultArrays got = RuntimeDenoise(m.runtime_model, m.runtime_body, ReadObservationArrays(path), path,
                                            RuntimeOptions(std::nullopt));
    ExpectSameResult(want, got, path);
  }
}

// The smaller shipped denoiser (data/models/denoiser-cpu: widths 256, the seed's absolute
// decoder output and posterior), which latency-bound users pick: another network form through
// both paths.
TEST(RuntimeEquivalence, TheCpuSizeDenoiserMatchesTheLibTorchPathToo) {
  const std::string dir = std::string(MDVAE_SOURCE_DIR) + "/data/models/denoiser-cpu";
  const Models& m = SharedModels();
  const MotionDenoiser torch_model = LoadDenoiserFolder(dir);
  const RuntimeModel runtime_model = LoadRuntimeModel(dir);
  EXPECT_EQ(runtime_model.prior.lstm_hidden, 256);
  const std::string path = Samples()[0];
  const DenoiseResult want = Denoise(torch_model, m.torch_body, ReadObservation(path), path, TorchOptions(std::nullopt));
  const ResultArrays got =
      RuntimeDenoise(runtime_model, m.runtime_body, ReadObservationArrays(path), path, RuntimeOptions(std::nullopt));
  ExpectSameResult(want, got, path + " (denoiser-cpu)");
}

TEST(RuntimeEquivalence, PerFrameFusionAndRawCanonicalFramesMatchToo) {
  const Models& m = SharedModels();
  InferenceOptions inference = InferenceOptionsOf(m.torch_model->config());
  inference.canonical_sigma_frames = 0;
  inference.fusion_observation_sigma_frames = 0;
  inference.fusion_decoder_sigma_frames = 0;
  for (const std::string& path : Samples()) {
    const DenoiseResult want =
        Denoise(m.torch_model, m.torch_body, ReadObservation(path), path, TorchOptions(inference));
    const ResultArrays got =
        RuntimeDenoise(m.runtime_model, m.runtime_body, ReadObservationArrays(path), path, RuntimeOptions(inference));
    ExpectSameResult(want, got, path + " (per-frame fusion)");
  }
}

TEST(RuntimeEquivalence, BothSamplesInOneCallShareForwardPassesAndStillMatch) {
  const Models& m = SharedModels();
  const std::vector<std::string> paths = Samples();
  std::vector<Observation> observations;
  std::vector<ObservationArrays> arrays;
  for (const auto& p : paths) {
    observations.push_back(ReadObservation(p));
    arrays.push_back(ReadObservationArrays(p));
  }
  const std::vector<DenoiseResult> want =
      Denoise(m.torch_model, m.torch_body, observations, paths, TorchOptions(std::nullopt));
  const std::vector<ResultArrays> got =
      RuntimeDenoise(m.runtime_model, m.runtime_body, arrays, paths, RuntimeOptions(std::nullopt));
  ASSERT_EQ(got.size(), want.size());
  for (size_t k = 0; k < paths.size(); ++k) ExpectSameResult(want[k], got[k], paths[k] + " (batched)");
}

// Other frame rates (resampled to 30 Hz and back, the states blended and re-projected) and a
// clip shorter than a window (one window of its own length).
TEST(RuntimeEquivalence, OtherRatesAndAClipShorterThanAWindowMatch) {
  const Models& m = SharedModels();
  const std::string path = Samples()[1];
  struct Case {
    double fps;
    int64_t frames;
  };
  for (const Case c : {Case{60.0, 185}, Case{24.0, 20}}) {
    Observation obs = ReadObservation(path);
    obs.joints = obs.joints.narrow(0, 0, c.frames).contiguous();
    obs.mask = obs.mask.narrow(0, 0, c.frames).contiguous();
    obs.fps = c.fps;
    ObservationArrays arrays = ReadObservationArrays(path);
    arrays.frames = c.frames;
    arrays.joints.resize(static_cast<size_t>(c.frames * 66));
    arrays.mask.resize(static_cast<size_t>(c.frames * 22));
    arrays.fps = c.fps;
    const DenoiseResult want = Denoise(m.torch_model, m.torch_body, obs, path, TorchOptions(std::nullopt));
    const ResultArrays got =
        RuntimeDenoise(m.runtime_model, m.runtime_body, arrays, path, RuntimeOptions(std::nullopt));
    ExpectSameResult(want, got, path + " at " + std::to_string(c.fps) + " Hz, " + std::to_string(c.frames) + " frames");
  }
}

// A long clip in segments (here the 185-frame sample in cores of 2 s: [0, 60), [60, 120),
// [120, 185)), read from its file a segment at a time: each piece equals the LibTorch path's
// piece, the shape fitted to the first segment in both.
TEST(RuntimeEquivalence, ALongClipInSegmentsMatchesTheLibTorchPathsPieces) {
  const Models& m = SharedModels();
  const std::string path = Samples()[1];
  DenoiseOptions torch_options = TorchOptions(std::nullopt);
  RuntimeDenoiseOptions runtime_options = RuntimeOptions(std::nullopt);
  torch_options.segment_seconds = runtime_options.segment_seconds = 2.0;
  torch_options.segment_margin_seconds = runtime_options.segment_margin_seconds = 1.0;
  std::vector<DenoiseResult> want;
  DenoiseInPieces(m.torch_model, m.torch_body, ObservationSource::Open(path), torch_options,
                  [&](DenoiseResult&& piece) { want.push_back(std::move(piece)); });
  const ObservationRows source = ObservationRows::Open(path);
  EXPECT_EQ(RuntimeSegmentCount(source, runtime_options), 3);
  std::vector<ResultArrays> got;
  RuntimeDenoiseInPieces(m.runtime_model, m.runtime_body, source, runtime_options,
                         [&](ResultArrays&& piece) { got.push_back(std::move(piece)); });
  ASSERT_EQ(want.size(), 3u);
  ASSERT_EQ(got.size(), 3u);
  for (size_t k = 0; k < got.size(); ++k) ExpectSameResult(want[k], got[k], path + " piece " + std::to_string(k));
  EXPECT_EQ(got[0].frames + got[1].frames + got[2].frames, 185);
}

// With the shape given, the segments' fused joints are the whole clip's (every stage after the
// shape is local in time, denoise/clip_segments.h), here from memory. The margin must cover a
// window and the temporal fusion's reach (~2.2 s at the shipped widths; at 1.5 s the seams'
// frames differ by 3.5e-5 m).
TEST(RuntimeEquivalence, SegmentsWithTheShapeGivenJoinToTheWholeClipsJoints) {
  const Models& m = SharedModels();
  const std::string path = Samples()[0];
  ObservationArrays obs = ReadObservationArrays(path);
  obs.betas.assign(10, 0.0);
  RuntimeDenoiseOptions options = RuntimeOptions(std::nullopt);
  const ResultArrays whole = RuntimeDenoise(m.runtime_model, m.runtime_body, obs, path, options);
  options.segment_seconds = 3.0;
  options.segment_margin_seconds = 2.5;
  std::vector<double> joined;
  int64_t pieces = 0;
  RuntimeDenoiseInPieces(m.runtime_model, m.runtime_body, ObservationRows(obs, path), options,
                         [&](ResultArrays&& piece) {
                           joined.insert(joined.end(), piece.joints.begin(), piece.joints.end());
                           ++pieces;
                         });
  EXPECT_EQ(pieces, 2);  // cores [0, 90), [90, 185)
  ASSERT_EQ(joined.size(), whole.joints.size());
  double worst = 0;
  for (size_t i = 0; i < joined.size(); ++i) worst = std::max(worst, std::abs(joined[i] - whole.joints[i]));
  EXPECT_LT(worst, 1e-5);
}

TEST(RuntimeEquivalence, TheWrittenFilesHoldTheSameKeysAndValues) {
  const Models& m = SharedModels();
  const std::string path = Samples()[1];
  DenoiseResult want = Denoise(m.torch_model, m.torch_body, ReadObservation(path), path, TorchOptions(std::nullopt));
  ResultArrays got = RuntimeDenoise(m.runtime_model, m.runtime_body, ReadObservationArrays(path), path,
                                    RuntimeOptions(std::nullopt));
  want.runtime_s = got.runtime_s = 0.25;
  const std::string dir = testing::TempDir();
  WriteDenoiseResult(dir + "/torch.npz", want);
  WriteResultArrays(dir + "/runtime.npz", got);
  const Npz a = ReadNpz(dir + "/torch.npz"), b = ReadNpz(dir + "/runtime.npz");
  ASSERT_EQ(a.Keys(), b.Keys());
  for (const std::string& key : a.Keys()) {
    const NpyArray& x = a.Get(key);
    const NpyArray& y = b.Get(key);
    EXPECT_EQ(x.dtype, y.dtype) << key;
    EXPECT_EQ(x.shape, y.shape) << key;
    if (x.dtype == DType::kUnicode) {
      EXPECT_EQ(x.text, y.text) << key;
    } else {
      EXPECT_LT(testing::MaxAbsDiff(x.ToTensor().to(torch::kFloat64), y.ToTensor().to(torch::kFloat64)), 1e-5)
          << key;
    }
  }
}

}  // namespace
}  // namespace mdvae
