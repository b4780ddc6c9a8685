// A denoiser model folder (MODEL_DIR: best.npz, checkpoint.npz, denoiser.json, metrics.csv;
// denoise/denoiser_checkpoint.h has the .npz's keys) as both loaders read it: the LibTorch
// model (LoadDenoiserFolder) and the runtime's lean network (runtime/runtime_model.h).
// LibTorch-free.
#pragma once

#include <string>

#include "config/denoiser_config.h"

namespace mdvae {

// MODEL_DIR/best.npz if present, else MODEL_DIR/checkpoint.npz; throws "<MODEL_DIR>: no
// best.npz or checkpoint.npz (not a denoiser model folder?)" if neither exists.
std::string FindDenoiserCheckpoint(const std::string& model_dir);

// The checkpoint's config with the inference settings (config/inference_options.h) of
// MODEL_DIR/denoiser.json when present (else as it is), so that a value tuned after
// fine-tuning is set by editing that file. Any other key of the json that differs from the
// checkpoint's throws "MODEL_DIR/denoiser.json: 'KEY' is X but the checkpoint was fine-tuned
// with Y (a denoiser.json of another model?)".
DenoiserConfig FolderDenoiserConfig(const std::string& model_dir, const DenoiserConfig& checkpoint_config);

}  // namespace mdvae
