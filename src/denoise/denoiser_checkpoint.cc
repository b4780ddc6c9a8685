#include "denoise/denoiser_checkpoint.h"

#include <filesystem>
#include <functional>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/error.h"
#include "config/inference_options.h"
#include "config/model_folder.h"
#include "io_torch/npy_tensor.h"
#include "config/dvae_config.h"

namespace mdvae {

Npz DenoiserArchive(MotionDenoiser& model, int64_t epoch) {
  Npz npz;
  npz.Set("config", NpyArray::FromString(DenoiserConfigToJson(model->config())));
  npz.Set("prior_config", NpyArray::FromString(DvaeConfigToJson(model->dvae()->config())));
  npz.Set("epoch", torch::tensor(epoch, torch::kInt64));
  for (const auto& item : model->named_parameters()) {
    npz.Set("model/" + item.key(), item.value().detach().to(torch::kFloat32).contiguous());
  }
  for (const auto& item : model->named_buffers()) {
    npz.Set("model/" + item.key(), item.value().detach().contiguous());
  }
  return npz;
}

void SaveDenoiser(const std::string& path, MotionDenoiser& model, int64_t epoch) {
  // Stored, not deflated: float32 weights deflate by only ~8 %, and inflating them was most of a
  // fresh process's start-up (docs/denoising.md "Runtime").
  WriteNpz(path, DenoiserArchive(model, epoch), /*compress=*/false);
}

void LoadDenoiserWeights(const Npz& npz, MotionDenoiser& model) {
  const std::string& path = npz.path();
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;
  auto check = [&](const torch::OrderedDict<std::string, torch::Tensor>& named) {
    for (const auto& item : named) {
      const std::string key = "model/" + item.key();
      if (!npz.Has(key)) throw MakeError(path, "missing key '", key, "'");
      torch::Tensor t = npz.Tensor(key);
      if (t.sizes() != item.value().sizes()) {
        throw MakeError(path, "'", key, "' has shape ", t.sizes(), ", expected ", item.value().sizes());
      }
      copies.emplace_back(item.value(), std::move(t));
    }
  };
  check(model->named_parameters());
  check(model->named_buffers());
  torch::NoGradGuard no_grad;
  for (auto& [dst, src] : copies) dst.copy_(src);
}

namespace {

// The model of the file, built with the file's config after `adjust` (when given) has seen it:
// the config is the model's for good once it is built.
MotionDenoiser LoadDenoiserAdjusted(const std::string& path,
                                    const std::function<void(DenoiserConfig*)>& adjust) {
  const Npz npz = ReadNpz(path);
  const DvaeConfig prior = DvaeConfigFromJson(npz.Get("prior_config").text, path + ": 'prior_config'");
  DenoiserConfig config = DenoiserConfigFromJson(npz.Get("config").text, path + ": 'config'");
  if (adjust) adjust(&config);
  MotionDenoiser model(MotionDvae(prior), config);
  LoadDenoiserWeights(npz, model);
  model->eval();
  return model;
}

}  // namespace

MotionDenoiser LoadDenoiser(const std::string& path) { return LoadDenoiserAdjusted(path, nullptr); }

MotionDenoiser LoadDenoiserFolder(const std::string& model_dir) {
  const std::string checkpoint = FindDenoiserCheckpoint(model_dir);
  return LoadDenoiserAdjusted(checkpoint,
                              [&](DenoiserConfig* config) { *config = FolderDenoiserConfig(model_dir, *config); });
}

}  // namespace mdvae
