#include "denoise/finetune_checkpoint.h"

#include <filesystem>
#include <map>

#include "common/error.h"
#include "denoise/denoiser_checkpoint.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

constexpr char kOptimPrefix[] = "optim/";

torch::Tensor Scalar64(int64_t v) { return torch::tensor(v, torch::kInt64).reshape({}); }

int64_t GetInt(const Npz& npz, const std::string& key) {
  return static_cast<int64_t>(npz.Get(key).ScalarAsDouble(npz.path() + ": '" + key + "'"));
}

}  // namespace

void SaveFinetuneCheckpoint(const std::string& path, MotionDenoiser& model, const Adamax& optimizer,
                            const at::Generator& rng, const FinetuneProgress& progress) {
  Npz npz = DenoiserArchive(model, progress.epochs_done);
  for (const auto& [key, t] : optimizer.ExportState(model->named_parameters(), kOptimPrefix)) {
    npz.Set(key, t.contiguous());
  }
  npz.Set("rng/torch", rng.get_state().contiguous());
  npz.Set("finetune/epochs_done", Scalar64(progress.epochs_done));
  npz.Set("finetune/best_epoch", Scalar64(progress.best_epoch));
  npz.Set("finetune/since_best", Scalar64(progress.since_best));
  npz.Set("finetune/best_val_loss", torch::tensor(progress.best_val_loss, torch::kFloat64).reshape({}));
  npz.Set("finetune/train_windows", Scalar64(progress.train_windows));
  npz.Set("finetune/val_windows", Scalar64(progress.val_windows));
  npz.Set("finetune/metrics", NpyArray::FromString(progress.metrics_csv));
  WriteNpz(path, npz);
}

void LoadFinetuneCheckpoint(const std::string& path, MotionDenoiser& model, Adamax* optimizer,
                            at::Generator* rng, FinetuneProgress* progress) {
  if (!std::filesystem::exists(path)) throw Error(path, "checkpoint not found (nothing to resume)");
  const Npz npz = ReadNpz(path);
  if (!npz.Has("finetune/epochs_done")) {
    throw Error(path, "holds no fine-tuning state (a best.npz, or written before runs could resume)");
  }
  // Everything is read and checked before the model, optimizer or generator change.
  FinetuneProgress p;
  p.epochs_done = static_cast<int>(GetInt(npz, "finetune/epochs_done"));
  p.best_epoch = static_cast<int>(GetInt(npz, "finetune/best_epoch"));
  p.since_best = static_cast<int>(GetInt(npz, "finetune/since_best"));
  p.best_val_loss = npz.Get("finetune/best_val_loss").ScalarAsDouble(path + ": 'finetune/best_val_loss'");
  p.train_windows = GetInt(npz, "finetune/train_windows");
  p.val_windows = GetInt(npz, "finetune/val_windows");
  p.metrics_csv = npz.Get("finetune/metrics").text;
  std::map<std::string, torch::Tensor> optim_state;
  for (const auto& key : npz.Keys()) {
    if (key.rfind(kOptimPrefix, 0) == 0) optim_state[key] = npz.Tensor(key);
  }
  const torch::Tensor rng_state = npz.Tensor("rng/torch");
  if (rng != nullptr && (rng_state.scalar_type() != torch::kUInt8 || rng_state.numel() != rng->get_state().numel())) {
    throw Error(path, "'rng/torch' is not a CPU generator state");
  }
  if (optimizer != nullptr) optimizer->CheckState(model->named_parameters(), optim_state, path, kOptimPrefix);
  LoadDenoiserWeights(npz, model);
  if (optimizer != nullptr) optimizer->ImportState(model->named_parameters(), optim_state, path, kOptimPrefix);
  if (rng != nullptr) rng->set_state(rng_state.contiguous());
  if (progress != nullptr) *progress = p;
}

}  // namespace mdvae
