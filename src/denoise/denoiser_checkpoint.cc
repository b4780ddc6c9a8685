#include "denoise/denoiser_checkpoint.h"

#include <filesystem>
#include <functional>
#include <set>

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

namespace {

// Copies the archive's model/<name> tensor into each named tensor `wanted` accepts, after
// checking every one of them: a missing or mis-shaped key throws before anything is copied.
void CopyNamedTensors(const Npz& npz, const std::vector<torch::OrderedDict<std::string, torch::Tensor>>& groups,
                      const std::function<bool(const torch::Tensor&)>& wanted) {
  const std::string& path = npz.path();
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;
  for (const auto& named : groups) {
    for (const auto& item : named) {
      if (!wanted(item.value())) continue;
      const std::string key = "model/" + item.key();
      if (!npz.Has(key)) throw MakeError(path, "missing key '", key, "'");
      torch::Tensor t = npz.Tensor(key);
      if (t.sizes() != item.value().sizes()) {
        throw MakeError(path, "'", key, "' has shape ", t.sizes(), ", expected ", item.value().sizes());
      }
      copies.emplace_back(item.value(), std::move(t));
    }
  }
  torch::NoGradGuard no_grad;
  for (auto& [dst, src] : copies) dst.copy_(src);
}

}  // namespace

void LoadDenoiserWeights(const Npz& npz, MotionDenoiser& model) {
  CopyNamedTensors(npz, {model->named_parameters(), model->named_buffers()},
                   [](const torch::Tensor&) { return true; });
}

void LoadFineTunedWeights(const Npz& npz, MotionDenoiser& model) {
  // A prior's checkpoint has a config too (its DvaeConfig); only a denoiser's has both.
  if (!npz.Has("prior_config") || !npz.Has("config")) {
    throw MakeError(npz.path(), "holds no denoiser config (a prior's checkpoint, not a fine-tuned denoiser?)");
  }
  const DenoiserConfig source = DenoiserConfigFromJson(npz.Get("config").text, npz.path() + ": 'config'");
  if (source.observation != model->config().observation) {
    throw MakeError(npz.path(), "was fine-tuned on '", source.observation, "' observations, this model reads '",
                    model->config().observation, "'");
  }
  // The parameters fine-tuning optimises, by identity: their names are those of the whole model.
  // Buffers stay the new prior's: the normalisers' statistics come from the prior's training data
  // and fine-tuning never changes them.
  std::set<const void*> trainable;
  for (const torch::Tensor& p : model->TrainableParameters()) trainable.insert(p.unsafeGetTensorImpl());
  CopyNamedTensors(npz, {model->named_parameters()},
                   [&](const torch::Tensor& t) { return trainable.count(t.unsafeGetTensorImpl()) > 0; });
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
