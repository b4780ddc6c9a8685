#include "prior/checkpoint.h"

#include <filesystem>
#include <map>

#include "common/error.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

// Parameters and buffers under one namespace ("model/<name>").
torch::OrderedDict<std::string, torch::Tensor> ModelTensors(MotionDvae& model) {
  torch::OrderedDict<std::string, torch::Tensor> all = model->named_parameters(/*recurse=*/true);
  for (const auto& b : model->named_buffers(/*recurse=*/true)) all.insert(b.key(), b.value());
  return all;
}

// "NAME.exp_avg" (Adamax::ExportState) <-> "optim/NAME/exp_avg" (the file).
std::string FileKey(const std::string& export_key) {
  const size_t dot = export_key.rfind('.');
  return "optim/" + export_key.substr(0, dot) + "/" + export_key.substr(dot + 1);
}
std::string ExportKey(const std::string& file_key) {
  const std::string rest = file_key.substr(6);  // after "optim/"
  const size_t slash = rest.rfind('/');
  return rest.substr(0, slash) + "." + rest.substr(slash + 1);
}

}  // namespace

void SaveCheckpoint(const std::string& path, MotionDvae& model, const Adamax* optimizer,
                    const at::Generator* rng, const TrainingProgress& progress) {
  Npz npz;
  npz.Set("config", NpyArray::FromString(DvaeConfigToJson(model->config())));
  for (const auto& item : ModelTensors(model)) {
    npz.Set("model/" + item.key(), item.value().detach().contiguous());
  }
  if (optimizer != nullptr) {
    for (const auto& [key, t] : optimizer->ExportState(model->named_parameters())) {
      npz.Set(FileKey(key), t.contiguous());
    }
  }
  if (rng != nullptr) npz.Set("rng/torch", rng->get_state().contiguous());
  npz.Set("epoch", ScalarTensor(progress.epoch));
  npz.Set("batch", ScalarTensor(progress.batch));
  npz.Set("step", ScalarTensor(progress.step));
  npz.Set("data/seed", ScalarTensor(progress.seed));
  npz.Set("data/num_windows", ScalarTensor(progress.num_windows));
  npz.Set("best_val_loss", ScalarTensor(progress.best_val_loss));
  npz.Set("best_val_kl_weight", ScalarTensor(progress.best_val_kl_weight));
  npz.Set("train/sums", torch::tensor(progress.epoch_sums.empty() ? std::vector<double>{}
                                                                   : progress.epoch_sums,
                                      torch::kFloat64));
  npz.Set("train/seconds", ScalarTensor(progress.epoch_seconds));
  // Weights are float32 noise to deflate; storing keeps saving fast.
  WriteNpz(path, npz, /*compress=*/false);
}

DvaeConfig ReadCheckpointConfig(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path, "checkpoint not found");
  const Npz npz = ReadNpz(path);
  return DvaeConfigFromJson(npz.Get("config").text, path + ": 'config'");
}

void CheckConfigMatches(const DvaeConfig& stored, const DvaeConfig& requested,
                        const std::string& where) {
  const std::pair<const char*, std::pair<int, int>> sizes[] = {
      {"state_dim", {stored.state_dim, requested.state_dim}},
      {"latent_dim", {stored.latent_dim, requested.latent_dim}},
      {"lstm_hidden", {stored.lstm_hidden, requested.lstm_hidden}},
      {"mlp_hidden", {stored.mlp_hidden, requested.mlp_hidden}}};
  for (const auto& [name, v] : sizes) {
    if (v.first != v.second) {
      throw MakeError(where, "checkpoint config '", stored.name, "' (", name, " ", v.first,
                      ") does not match the requested config '", requested.name, "' (", name, " ",
                      v.second, ")");
    }
  }
  if (stored.posterior_state != requested.posterior_state) {
    throw MakeError(where, "checkpoint config '", stored.name, "' (posterior_state ", stored.posterior_state,
                    ") does not match the requested config '", requested.name, "' (posterior_state ",
                    requested.posterior_state, ")");
  }
  if (stored.decoder_output != requested.decoder_output) {
    throw MakeError(where, "checkpoint config '", stored.name, "' (decoder_output ", stored.decoder_output,
                    ") does not match the requested config '", requested.name, "' (decoder_output ",
                    requested.decoder_output, ")");
  }
}

void LoadCheckpoint(const std::string& path, MotionDvae& model, Adamax* optimizer,
                    at::Generator* rng, TrainingProgress* progress) {
  if (!std::filesystem::exists(path)) throw Error(path, "checkpoint not found");
  const Npz npz = ReadNpz(path);
  const DvaeConfig stored = DvaeConfigFromJson(npz.Get("config").text, path + ": 'config'");
  CheckConfigMatches(stored, model->config(), path);

  // Check every tensor before changing anything.
  std::vector<std::pair<torch::Tensor, torch::Tensor>> copies;
  for (const auto& item : ModelTensors(model)) {
    const std::string key = "model/" + item.key();
    const torch::Tensor t = npz.Tensor(key);
    if (t.sizes() != item.value().sizes()) {
      throw MakeError(path, "'", key, "' has shape ", t.sizes(), ", the model expects ",
                      item.value().sizes());
    }
    copies.emplace_back(item.value(), t);
  }
  std::map<std::string, torch::Tensor> optim_state;
  if (optimizer != nullptr) {
    for (const auto& key : npz.Keys()) {
      if (key.rfind("optim/", 0) == 0) optim_state[ExportKey(key)] = npz.Tensor(key);
    }
  }
  torch::Tensor rng_state;
  if (rng != nullptr) {
    rng_state = npz.Tensor("rng/torch");
    if (rng_state.scalar_type() != torch::kUInt8 ||
        rng_state.numel() != rng->get_state().numel()) {
      throw MakeError(path, "'rng/torch' is not a CPU generator state");
    }
  }
  TrainingProgress p;
  if (progress != nullptr) {
    p.epoch = NpzScalarInt(npz, "epoch");
    p.batch = NpzScalarInt(npz, "batch");
    p.step = NpzScalarInt(npz, "step");
    p.seed = NpzScalarInt(npz, "data/seed");
    p.num_windows = NpzScalarInt(npz, "data/num_windows");
    p.best_val_loss = npz.Get("best_val_loss").ScalarAsDouble(path + ": 'best_val_loss'");
    if (npz.Has("best_val_kl_weight")) {
      p.best_val_kl_weight = npz.Get("best_val_kl_weight").ScalarAsDouble(path + ": 'best_val_kl_weight'");
    }
    const auto sums = npz.Tensor("train/sums").to(torch::kFloat64).contiguous();
    p.epoch_sums.assign(sums.data_ptr<double>(), sums.data_ptr<double>() + sums.numel());
    p.epoch_seconds = npz.Get("train/seconds").ScalarAsDouble(path + ": 'train/seconds'");
  }

  if (optimizer != nullptr) optimizer->CheckState(model->named_parameters(), optim_state, path);
  {
    torch::NoGradGuard no_grad;
    for (auto& [dst, src] : copies) dst.copy_(src);
  }
  if (optimizer != nullptr) optimizer->ImportState(model->named_parameters(), optim_state, path);
  if (rng != nullptr) rng->set_state(rng_state.contiguous());
  if (progress != nullptr) *progress = p;
}

MotionDvae LoadModelFromCheckpoint(const std::string& path) {
  MotionDvae model(ReadCheckpointConfig(path));
  LoadCheckpoint(path, model, nullptr, nullptr, nullptr);
  model->eval();
  return model;
}

std::string FindModelCheckpoint(const std::string& run_dir) {
  const std::filesystem::path dir(run_dir);
  for (const char* name : {"best.npz", "checkpoint.npz"}) {
    if (std::filesystem::exists(dir / name)) return (dir / name).string();
  }
  throw Error(run_dir, "no best.npz or checkpoint.npz (not a training run folder?)");
}

}  // namespace mdvae
