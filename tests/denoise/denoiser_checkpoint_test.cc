#include "denoise/denoiser_checkpoint.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "common/atomic_file.h"
#include "denoise/denoise_test_util.h"
#include "io/npy.h"
#include "io/npz.h"
#include "io/npz_select.h"
#include "test_support.h"

namespace mdvae {
namespace {

using denoise_test::TinyDenoiser;
using denoise_test::TinyDenoiserConfig;
using denoise_test::TinyDvaeConfig;
using testing::ErrorOf;

// A model folder: best.npz of a tiny denoiser (decoder variance 6.85) and a denoiser.json.
std::string ModelFolder(const std::string& json) {
  const std::string dir = testing::TempDir();
  DenoiserConfig config = TinyDenoiserConfig();
  config.decoder_variance_cm2 = 6.85;
  MotionDenoiser model(MotionDvae(TinyDvaeConfig()), config);
  SaveDenoiser(dir + "/best.npz", model, 1);
  if (!json.empty()) WriteFileAtomically(dir + "/denoiser.json", json);
  return dir;
}

std::string JsonOf(const DenoiserConfig& c) { return DenoiserConfigToJson(c); }

TEST(SaveDenoiser, StoresTheWeightsUncompressed) {
  const std::string dir = ModelFolder("");
  // Stored entries hold every serialized array byte for byte (deflated float weights would
  // take ~8 % less), and the mapped reader of the runtime reads what the whole-file one does.
  const Npz whole = ReadNpz(dir + "/best.npz");
  const Npz selected = ReadNpzSelected(dir + "/best.npz", {});
  ASSERT_EQ(selected.Keys(), whole.Keys());
  size_t serialized = 0;
  for (const std::string& key : whole.Keys()) {
    const std::string npy = SerializeNpy(whole.Get(key));
    serialized += npy.size();
    EXPECT_NE(ReadFileToString(dir + "/best.npz").find(npy), std::string::npos) << key << " is not stored";
    EXPECT_EQ(selected.Get(key).data, whole.Get(key).data) << key;
    EXPECT_EQ(selected.Get(key).text, whole.Get(key).text) << key;
  }
  EXPECT_GT(serialized, 10000u);
}

TEST(LoadDenoiserFolder, InferenceSettingsComeFromDenoiserJson) {
  DenoiserConfig c = TinyDenoiser(4)->config();
  // Without a json: the checkpoint's own settings.
  EXPECT_DOUBLE_EQ(LoadDenoiserFolder(ModelFolder(""))->config().decoder_variance_cm2, 6.85);
  c.decoder_variance_cm2 = 9.0;
  c.canonical_sigma_frames = 3.0;
  c.fusion_observation_sigma_frames = 4.5;
  c.fusion_decoder_sigma_frames = 2.5;
  const MotionDenoiser m = LoadDenoiserFolder(ModelFolder(JsonOf(c)));
  EXPECT_DOUBLE_EQ(m->config().decoder_variance_cm2, 9.0);
  EXPECT_DOUBLE_EQ(m->config().canonical_sigma_frames, 3.0);
  EXPECT_DOUBLE_EQ(m->config().fusion_observation_sigma_frames, 4.5);
  EXPECT_DOUBLE_EQ(m->config().fusion_decoder_sigma_frames, 2.5);
}

TEST(LoadDenoiserFolder, RefusesTheJsonOfAnotherModel) {
  DenoiserConfig c = TinyDenoiser(4)->config();
  c.window = 9;
  const std::string dir = ModelFolder(JsonOf(c));
  EXPECT_EQ(ErrorOf([&] { LoadDenoiserFolder(dir); }),
            dir + "/denoiser.json: 'window' is 9 but the checkpoint was fine-tuned with 6 (a denoiser.json of "
                  "another model?)");
  const std::string bad = ModelFolder("{\"decoder_variance_cm2\": -2}");
  EXPECT_EQ(ErrorOf([&] { LoadDenoiserFolder(bad); }),
            bad + "/denoiser.json: decoder_variance_cm2 must be > 0, got -2");
  const std::string bad_width = ModelFolder("{\"fusion_decoder_sigma_frames\": -1}");
  EXPECT_EQ(ErrorOf([&] { LoadDenoiserFolder(bad_width); }),
            bad_width + "/denoiser.json: fusion kernel widths must be >= 0, got -1");
}

// Every parameter of `model`, cloned, by name.
std::map<std::string, torch::Tensor> ParametersOf(MotionDenoiser& model) {
  std::map<std::string, torch::Tensor> out;
  for (const auto& item : model->named_parameters()) out[item.key()] = item.value().detach().clone();
  return out;
}

TEST(LoadFineTunedWeights, TakesTheEncoderAndPredictorsAndKeepsTheDecoderAndPrior) {
  MotionDenoiser source = TinyDenoiser(1), target = TinyDenoiser(2);
  const std::string path = testing::TempDir() + "/source.npz";
  SaveDenoiser(path, source, 3);
  const auto from = ParametersOf(source), before = ParametersOf(target);
  std::set<const void*> trainable;
  for (const torch::Tensor& p : target->TrainableParameters()) trainable.insert(p.unsafeGetTensorImpl());
  LoadFineTunedWeights(ReadNpz(path), target);
  // Tensors the two seeds drew differently (GroupNorm's unit weights are alike in both).
  int copied = 0, kept = 0;
  for (const auto& item : target->named_parameters()) {
    const torch::Tensor& now = item.value();
    const bool differ = !torch::equal(from.at(item.key()), before.at(item.key()));
    if (trainable.count(now.unsafeGetTensorImpl())) {
      EXPECT_TRUE(torch::equal(now, from.at(item.key()))) << item.key() << " not taken";
      copied += differ;
    } else {
      EXPECT_TRUE(torch::equal(now, before.at(item.key()))) << item.key() << " of the frozen prior changed";
      kept += differ;
    }
  }
  EXPECT_GT(copied, 10);
  EXPECT_GT(kept, 10);
  // The encoder's part of it, by name: e.g. its data LSTM, and nothing of the decoder.
  EXPECT_TRUE(from.count("dvae.encoder.data_lstm.weight_ih_l0"));
  EXPECT_TRUE(torch::equal(target->named_parameters()["dvae.encoder.data_lstm.weight_ih_l0"],
                           from.at("dvae.encoder.data_lstm.weight_ih_l0")));
}

TEST(LoadFineTunedWeights, RefusesAnotherShapeObservationOrAPriorAndLeavesTheModelAsItWas) {
  MotionDenoiser target = TinyDenoiser(2);
  const auto before = ParametersOf(target);
  const auto unchanged = [&] {
    for (const auto& item : target->named_parameters()) {
      if (!torch::equal(item.value(), before.at(item.key()))) return false;
    }
    return true;
  };
  // A denoiser of a prior with another latent size.
  DvaeConfig wider = TinyDvaeConfig();
  wider.latent_dim = 5;
  MotionDenoiser other(MotionDvae(wider), TinyDenoiserConfig());
  const std::string shaped = testing::TempDir() + "/latent5.npz";
  SaveDenoiser(shaped, other, 1);
  const std::string error = ErrorOf([&] { LoadFineTunedWeights(ReadNpz(shaped), target); });
  EXPECT_EQ(error.rfind(shaped + ": 'model/dvae.encoder.", 0), 0u) << error;
  EXPECT_NE(error.find("has shape"), std::string::npos) << error;
  EXPECT_TRUE(unchanged());
  // One fine-tuned on SMPL parameters.
  DenoiserConfig smpl = TinyDenoiserConfig();
  smpl.observation = "smpl";
  MotionDenoiser smpl_model(MotionDvae(TinyDvaeConfig()), smpl);
  const std::string smpl_path = testing::TempDir() + "/smpl.npz";
  SaveDenoiser(smpl_path, smpl_model, 1);
  EXPECT_EQ(ErrorOf([&] { LoadFineTunedWeights(ReadNpz(smpl_path), target); }),
            smpl_path + ": was fine-tuned on 'smpl' observations, this model reads 'joints3d'");
  // A prior's archive (a config, but no prior_config beside it).
  const Npz archive = DenoiserArchive(target, 1);
  Npz prior;
  for (const std::string& key : archive.Keys()) {
    if (key != "prior_config") prior.Set(key, archive.Get(key));
  }
  const std::string prior_path = testing::TempDir() + "/prior.npz";
  WriteNpz(prior_path, prior);
  EXPECT_EQ(ErrorOf([&] { LoadFineTunedWeights(ReadNpz(prior_path), target); }),
            prior_path + ": holds no denoiser config (a prior's checkpoint, not a fine-tuned denoiser?)");
  EXPECT_TRUE(unchanged());
}

}  // namespace
}  // namespace mdvae
