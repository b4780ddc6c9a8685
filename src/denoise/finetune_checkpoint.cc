#include "denoise/finetune_checkpoint.h"

#include <filesystem>
#include <map>

#include "common/error.h"
#include "denoise/denoiser_checkpoint.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

constexpr char kOptimPrefix[] = "optim/";

}  // namespace

void SaveFinetuneCheckpoint(const std::string& path, MotionDenoiser& model, const Adamax& optimizer,
                            const at::Generator& rng, const FinetuneProgress& progress) {
  Npz npz = DenoiserArchive(model, progress.epochs_done);
  for (const auto& [key, t] : optimizer.ExportState(model->named_parameters(), kOptimPrefix)) {
    npz.Set(key, t.contiguous());
  }
  npz.Set("rng/torch", rng.get_state().contiguous());
  npz.Set("finetune/epochs_done", ScalarTensor(int64_t{progress.epochs_done}));
  npz.Set("finetune/best_epoch", ScalarTensor(int64_t{progress.best_epoch}));
  npz.Set("finetune/since_best", ScalarTensor(int64_t{progress.since_best}));
  npz.Set("finetune/best_val_loss", ScalarTensor(progress.best_val_loss));
  npz.Set("finetune/train_windows", ScalarTensor(progress.train_windows));
  npz.Set("finetune/val_windows", ScalarTensor(progress.val_windows));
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
  p.epochs_done = static_cast<int>(NpzScalarInt(npz, "finetune/epochs_done"));
  p.best_epoch = static_cast<int>(NpzScalarInt(npz, "finetune/best_epoch"));
  p.since_best = static_cast<int>(NpzScalarInt(npz, "finetune/since_best"));
  p.best_val_loss = npz.Get("finetune/best_val_loss").ScalarAsDouble(path + ": 'finetune/best_val_loss'");
  p.train_windows = NpzScalarInt(npz, "finetune/train_windows");
  p.val_windows = NpzScalarInt(npz, "finetune/val_windows");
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
