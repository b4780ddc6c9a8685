#include "denoise/denoiser_checkpoint.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mdvae
