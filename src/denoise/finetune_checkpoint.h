// Where an unsupervised fine-tuning run stands after a finished epoch, saved in
// MODEL_DIR/checkpoint.npz so that `mdvae finetune --resume` continues the run exactly (same
// data order, same samples, same Adamax state). The file is a denoiser archive
// (denoise/denoiser_checkpoint.h: LoadDenoiser reads it as it is) with these keys added:
//   optim/<parameter name>.exp_avg|exp_inf|step   Adamax state of the trained parameters
//   rng/torch                 CPU generator state (uint8) of the window order and the samples
//   finetune/epochs_done, finetune/best_epoch, finetune/since_best          int64, 0-d
//   finetune/best_val_loss    float64, 0-d
//   finetune/train_windows, finetune/val_windows   the split the run was started on (int64)
//   finetune/metrics          metrics.csv so far (0-d unicode)
#pragma once

#include <ATen/CPUGeneratorImpl.h>

#include <cstdint>
#include <limits>
#include <string>

#include "denoise/motion_denoiser.h"
#include "prior/adamax.h"

namespace mdvae {

struct FinetuneProgress {
  int epochs_done = 0;     // finished epochs; the next one is 0-based epoch epochs_done
  int best_epoch = -1;     // 0-based epoch of the lowest validation loss (-1: none yet)
  double best_val_loss = std::numeric_limits<double>::infinity();
  int since_best = 0;      // epochs since that one (early stopping's count)
  int64_t train_windows = 0, val_windows = 0;
  std::string metrics_csv; // header included
};

// Atomic.
void SaveFinetuneCheckpoint(const std::string& path, MotionDenoiser& model, const Adamax& optimizer,
                            const at::Generator& rng, const FinetuneProgress& progress);

// Loads the weights, the optimizer and generator state and the progress, after checking all of
// them: throws "<path>: ..." and changes nothing for a missing file, a file without training state
// (a best.npz), or a model of other sizes.
void LoadFinetuneCheckpoint(const std::string& path, MotionDenoiser& model, Adamax* optimizer,
                            at::Generator* rng, FinetuneProgress* progress);

}  // namespace mdvae
