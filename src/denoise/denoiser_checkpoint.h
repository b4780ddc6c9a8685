// Saving and loading a fine-tuned MotionDenoiser as an .npz of named tensors:
//   model/<parameter name>   every parameter and buffer (dvae.*, initial_state.*, noise.*), float32
//   config                   the DenoiserConfig JSON (0-d unicode)
//   prior_config             the MotionDvae's DvaeConfig JSON (0-d unicode)
//   epoch                    0-d int64, the epoch that produced the weights
// MODEL_DIR holds best.npz (lowest validation loss), checkpoint.npz (last epoch),
// denoiser.json (the config, for people) and metrics.csv.
#pragma once

#include <string>

#include "denoise/motion_denoiser.h"

namespace mdvae {

// Atomic.
void SaveDenoiser(const std::string& path, MotionDenoiser& model, int64_t epoch);
// A model built from the file's own configs, in eval mode. Throws "<path>: ..." for a
// missing or mis-shaped parameter.
MotionDenoiser LoadDenoiser(const std::string& path);
// MODEL_DIR/best.npz if present, else MODEL_DIR/checkpoint.npz; throws if neither exists.
std::string FindDenoiserCheckpoint(const std::string& model_dir);

}  // namespace mdvae
