// Training checkpoints of Motion-DVAE as .npz archives of named tensors, readable
// with numpy (docs/checkpoint_format.md lists every key):
//   model/<parameter name>                 the MotionDvae parameters (float32)
//   optim/<parameter name>/exp_avg|exp_inf|step   Adamax state
//   rng/torch                              CPU generator state (uint8) of the sampler
//   epoch, batch, step                     where training stands (int64, 0-d)
//   data/seed, data/num_windows            the data order: epoch e's permutation is drawn
//                                          from a generator seeded with seed + e
//   train/sums, train/seconds              partial sums of the epoch in progress
//   best_val_loss                          best validation loss so far (float64)
//   best_val_kl_weight                     the KL weight that loss was measured with (float64;
//                                          absent in older files: read as 1, the default)
//   config                                 the DvaeConfig JSON (0-d unicode)
// Files are written atomically (WriteNpz). Loading checks everything before it
// changes the model, so a refused checkpoint leaves the model untouched.
#pragma once

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <limits>
#include <string>
#include <vector>

#include "prior/adamax.h"
#include "config/dvae_config.h"
#include "prior/motion_dvae.h"

namespace mdvae {

// Where a training run stands; saved with the weights so that a resumed run
// continues exactly (same data order, same learning-rate and KL schedule).
struct TrainingProgress {
  int64_t epoch = 0;       // the epoch in progress (0-based)
  int64_t batch = 0;       // next batch of that epoch (0: epoch not started)
  int64_t step = 0;        // optimizer steps taken
  int64_t seed = 0;        // data order and sampling seed
  int64_t num_windows = 0; // training windows the run was started on
  double best_val_loss = std::numeric_limits<double>::infinity();
  // The validation loss weights the KL term with the run's final KL weight; a loss measured with
  // another weight is not comparable, so the trainer starts the best anew when it changes.
  double best_val_kl_weight = 1.0;
  std::vector<double> epoch_sums;  // running sums of the epoch in progress (trainer-defined)
  double epoch_seconds = 0.0;      // wall time spent in the epoch in progress
};

// Writes `path` atomically. optimizer and rng may be null (weights-only file).
void SaveCheckpoint(const std::string& path, MotionDvae& model, const Adamax* optimizer,
                    const at::Generator* rng, const TrainingProgress& progress);

// The model config stored in a checkpoint. Throws for unreadable files.
DvaeConfig ReadCheckpointConfig(const std::string& path);

// Throws mdvae::Error("<where>: checkpoint config 'cpu' (lstm_hidden 256) does not match
// the requested config 'paper' (lstm_hidden 1024)") naming the first network size
// (state_dim, latent_dim, lstm_hidden, mlp_hidden) that differs. Training settings
// (epochs, batch size, learning rate) may differ.
void CheckConfigMatches(const DvaeConfig& stored, const DvaeConfig& requested,
                        const std::string& where);

// Loads weights (and, when non-null, optimizer state, generator state and progress)
// into objects built for `model->config()`. Refuses (throws, changing nothing) a
// config mismatch, a missing or mis-shaped parameter, or a truncated / corrupt file.
void LoadCheckpoint(const std::string& path, MotionDvae& model, Adamax* optimizer,
                    at::Generator* rng, TrainingProgress* progress);

// A model built from the checkpoint's own config with its weights, in eval mode.
MotionDvae LoadModelFromCheckpoint(const std::string& path);

// RUN_DIR/best.npz if present, else RUN_DIR/checkpoint.npz; throws if neither exists.
std::string FindModelCheckpoint(const std::string& run_dir);

}  // namespace mdvae
