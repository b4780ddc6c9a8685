#include "config/model_folder.h"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "common/atomic_file.h"
#include "common/error.h"
#include "config/inference_options.h"

namespace mdvae {

std::string FindDenoiserCheckpoint(const std::string& model_dir) {
  for (const char* name : {"best.npz", "checkpoint.npz"}) {
    const auto p = std::filesystem::path(model_dir) / name;
    if (std::filesystem::exists(p)) return p.string();
  }
  throw MakeError(model_dir, "no best.npz or checkpoint.npz (not a denoiser model folder?)");
}

DenoiserConfig FolderDenoiserConfig(const std::string& model_dir, const DenoiserConfig& checkpoint_config) {
  const std::filesystem::path json_path = std::filesystem::path(model_dir) / "denoiser.json";
  if (!std::filesystem::exists(json_path)) return checkpoint_config;
  const std::string where = json_path.string();
  const DenoiserConfig json = DenoiserConfigFromJson(ReadFileToString(where), where);
  // Compare everything else through the serialised form, with the inference settings taken over.
  DenoiserConfig expected = checkpoint_config;
  SetInferenceOptions(InferenceOptionsOf(json), &expected);
  const auto a = nlohmann::json::parse(DenoiserConfigToJson(expected));
  const auto b = nlohmann::json::parse(DenoiserConfigToJson(json));
  for (const auto& [key, value] : a.items()) {
    if (b[key] != value) {
      // Values are shown only when short: a whole prior config would push the hint off the
      // one error line.
      const std::string here = b[key].dump(), there = value.dump();
      if (here.size() + there.size() > 80) {
        throw MakeError(where, "'", key, "' differs from the checkpoint's (a denoiser.json of another model?)");
      }
      throw MakeError(where, "'", key, "' is ", here, " but the checkpoint was fine-tuned with ", there,
                      " (a denoiser.json of another model?)");
    }
  }
  return expected;
}

}  // namespace mdvae
