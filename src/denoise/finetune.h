// Unsupervised fine-tuning of the denoiser on noisy clips only (seed Sec. 5.2): the encoder,
// initial-state and noise predictors are trained by Adamax on the negative ELBO
// (denoise/internal/elbo_terms.h), the decoder and prior stay frozen. Windows of T+1 frames are cut
// with a stride from every clip; clips (never windows of one clip) are split into train and
// validation deterministically: clip i of the name-sorted list is validation when
// i % val_every == val_every - 1 (with fewer clips, the last clip; one clip: its last 20% of
// windows). Early stopping on the validation loss (full KL weight). With out_dir set, every
// finished epoch saves out_dir/checkpoint.npz with the run's state (denoise/finetune_checkpoint.h):
// a run that is stopped or killed is continued from its last finished epoch with `resume`.
#pragma once

#include <string>
#include <vector>

#include "denoise/motion_denoiser.h"
#include "denoise/observation_clip.h"

namespace mdvae {

class BodyModel;

struct FinetuneOptions {
  int max_epochs = 500;
  int patience = 10;          // epochs without a validation improvement before stopping
  int batch_size = 64;
  double learning_rate = 1e-4;
  int anneal_epochs = 20;     // motion-KL weight rises linearly 0 -> max_kl_weight over these epochs
  // The weight the annealing ends at. 1 is the ELBO; below 1 the posterior may carry more of the
  // observation (less drift towards the prior, more noise). Validation always uses weight 1.
  double max_kl_weight = 1.0;
  int stride = 10;
  int val_every = 10;
  uint64_t seed = 0;
  bool progress = false;
  std::string out_dir;        // empty: no files (tests)
  // Continue out_dir/checkpoint.npz exactly (same clips and options needed); without it an
  // out_dir that holds a checkpoint.npz is refused rather than overwritten.
  bool resume = false;
  double time_budget_minutes = 0;  // stop after the epoch that reaches this wall time (0: none)
};

struct FinetuneEpoch {
  int epoch = 0;
  double kl_weight = 0, train_loss = 0, val_loss = 0;
  double data = 0, motion_kl = 0, noise_kl = 0;  // validation terms
  double seconds = 0;
};

struct FinetuneResult {
  std::vector<FinetuneEpoch> epochs;  // the epochs of this call
  int best_epoch = -1;         // 0-based, over the whole run (a resumed one included)
  double best_val_loss = 0;
  int64_t train_windows = 0, val_windows = 0;
  int first_epoch = 0;         // 0-based epoch `epochs` starts at (> 0: resumed)
  // "max_epochs", "patience" or "time budget" (then `resume` continues the run).
  std::string stop_reason;
};

// clips sorted by name by the caller or not: the split sorts by name itself.
FinetuneResult FinetuneDenoiser(MotionDenoiser& model, const BodyModel& body,
                                std::vector<ObservationClip> clips, const FinetuneOptions& options);

// Validation loss (posterior-mean pass, KL weight 1) over a batch, in chunks.
double EvaluateDenoiserLoss(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                            int batch_size, std::vector<double>* terms = nullptr);

}  // namespace mdvae
