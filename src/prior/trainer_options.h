// Settings of one Motion-DVAE training run (prior/trainer.h). Zero means "take the
// value from the DvaeConfig" for epochs, batch size and learning rate.
#pragma once

#include <cstdint>
#include <string>

namespace mdvae {

struct TrainerOptions {
  std::string run_dir;               // checkpoint.npz, best.npz, metrics.csv, config.json
  int epochs = 0;                    // 0: config.epochs
  int batch_size = 0;                // 0: config.batch_size (the global batch over all ranks)
  double learning_rate = 0.0;        // 0: config.learning_rate (base of the step schedule)
  int64_t seed = 0;                  // weights init, data order (seed + epoch), sampling
  bool resume = false;               // continue RUN_DIR/checkpoint.npz exactly
  bool progress = true;              // progress bar on stderr (rank 0)
  double time_budget_minutes = 0.0;  // > 0: stop cleanly (with a checkpoint) after this wall time
  int64_t max_steps = 0;             // > 0: stop after this many steps in this invocation
  double reg_weight = 1.0;           // SMPL regulariser weight (seed: 1)
  int64_t eval_batch_size = 256;     // validation batch (no gradients)
};

}  // namespace mdvae
