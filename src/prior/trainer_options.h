// Settings of one Motion-DVAE training run (prior/trainer.h). Zero means "take the
// value from the DvaeConfig" for epochs, batch size and learning rate; the trainer resolves
// them once (ResolveTrainerOptions) and reads them from here only, so no network module and
// no other stage reads a training setting from the config.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "config/dvae_config.h"

namespace mdvae {

struct TrainerOptions {
  std::string run_dir;               // checkpoint.npz, best.npz, metrics.csv, config.json
  int epochs = 0;                    // 0: config.epochs
  // The epochs the learning-rate milestones and the KL annealing are scaled to (0: epochs).
  // More epochs than this continue at the schedule's final learning rate: a finished run
  // extended with a larger `epochs` and this at its old value goes on where it stopped,
  // where a larger `epochs` alone would rescale every milestone (and raise the rate).
  int schedule_epochs = 0;
  int batch_size = 0;                // 0: config.batch_size (the global batch over all ranks)
  double learning_rate = 0.0;        // 0: config.learning_rate (base of the step schedule)
  int64_t seed = 0;                  // weights init, data order (seed + epoch), sampling
  bool resume = false;               // continue RUN_DIR/checkpoint.npz exactly
  // With resume: continue the run (weights, Adamax state, schedule, step) on training data of
  // another size, e.g. with time warping switched on; its unfinished epoch starts again from its
  // first batch. Off, such a resume is refused, since an exact resume needs the same windows.
  bool resume_on_new_data = false;
  bool progress = true;              // progress bar on stderr (rank 0)
  double time_budget_minutes = 0.0;  // > 0: stop cleanly (with a checkpoint) after this wall time
  int64_t max_steps = 0;             // > 0: stop after this many steps in this invocation
  double reg_weight = 1.0;           // SMPL regulariser weight (seed: 1)
  int64_t eval_batch_size = 256;     // validation batch (no gradients)
  // Recipe knobs measured in docs/prior.md ("Ablations"); the defaults are the seed's.
  double adamax_beta2 = 0.999;       // decay of Adamax's infinity norm u
  double grad_clip_norm = 0.0;       // > 0: clip the global gradient norm to this before each step
  int kl_anneal_epochs_of_200 = 50;  // KL weight 0 -> kl_max over this share of a 200-epoch run (0: no annealing)
  // Final KL weight (beta). With sigma_x = 1 state unit (1 cm) the ELBO's optimum stops
  // encoding detail finer than about a centimetre per coordinate; beta < 1 is the same
  // objective with a smaller decoder variance (sigma_x^2 = beta), docs/prior.md.
  double kl_max = 1.0;
  // false: train on the posterior means (no reparameterised noise), a diagnostic that tells
  // whether the sampling noise is what keeps the decoder from using z (docs/prior.md).
  bool sample_latents = true;
  // Each training window is mirrored left-right (motion/mirror_state.h) with this probability,
  // drawn per step from a generator seeded by (seed, step): a resumed run makes the same draws.
  // 0 (the seed's recipe): no augmentation.
  double mirror_probability = 0.0;
  // Dropout on the hidden activations of every MLP (d_ini, d_x, d_z, e_ini, e_glob) during
  // training steps, its masks drawn from a generator seeded by (seed, step, rank) so that a
  // resumed run makes the same draws. 0 (the seed's recipe): none.
  double dropout = 0.0;
  // One sampling weight per training window (prior/window_sampling.h, e.g. the source balance
  // of `mdvae train --train_source_balance`): an epoch draws W windows with replacement by
  // these weights. Empty (the seed's recipe): every window once per epoch, in random order.
  std::vector<double> window_weights;
};

// options with every 0 of epochs, batch_size and learning_rate replaced by the config's value
// (and schedule_epochs 0 by epochs).
inline TrainerOptions ResolveTrainerOptions(TrainerOptions options, const DvaeConfig& config) {
  if (options.epochs <= 0) options.epochs = config.epochs;
  if (options.schedule_epochs <= 0) options.schedule_epochs = options.epochs;
  if (options.batch_size <= 0) options.batch_size = config.batch_size;
  if (options.learning_rate <= 0) options.learning_rate = config.learning_rate;
  return options;
}

}  // namespace mdvae
