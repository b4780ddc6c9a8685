// Saving and loading a fine-tuned MotionDenoiser as an .npz of named tensors:
//   model/<parameter name>   every parameter and buffer (dvae.*, initial_state.*, noise.*), float32
//   config                   the DenoiserConfig JSON (0-d unicode)
//   prior_config             the MotionDvae's DvaeConfig JSON (0-d unicode)
//   epoch                    0-d int64, the epoch that produced the weights
// MODEL_DIR holds best.npz (lowest validation loss), checkpoint.npz (last epoch, with the
// training state that resumes the run: denoise/finetune_checkpoint.h),
// denoiser.json (the config) and metrics.csv.
#pragma once

#include <string>

#include "config/model_folder.h"  // FindDenoiserCheckpoint, FolderDenoiserConfig
#include "denoise/motion_denoiser.h"
#include "io/npz.h"

namespace mdvae {

// Atomic.
void SaveDenoiser(const std::string& path, MotionDenoiser& model, int64_t epoch);
// The archive SaveDenoiser writes, for files that add keys of their own to it
// (denoise/finetune_checkpoint.h).
Npz DenoiserArchive(MotionDenoiser& model, int64_t epoch);
// Copies the archive's model/ tensors into `model`, every one checked first: a missing or
// mis-shaped one throws "<npz path>: ..." and leaves the model as it was.
void LoadDenoiserWeights(const Npz& npz, MotionDenoiser& model);
// Copies only the fine-tuned parts (the encoder, the initial-state and noise predictors) from
// the archive of another denoiser into `model`, whose frozen decoder and prior stay its own:
// fine-tuning for a prior trained further then starts from the last denoiser's weights instead of
// the prior's encoder and fresh predictors. Every tensor is checked first, as by LoadDenoiserWeights,
// and so is the observation the archive was fine-tuned on ("<npz path>: ..." on a mismatch).
void LoadFineTunedWeights(const Npz& npz, MotionDenoiser& model);
// A model built from the file's own configs, in eval mode. Throws "<path>: ..." for a
// missing or mis-shaped parameter.
MotionDenoiser LoadDenoiser(const std::string& path);
// The model of a folder: FindDenoiserCheckpoint's weights, built with the inference settings
// (denoise/inference_options.h) of MODEL_DIR/denoiser.json when present, so that a value tuned
// after fine-tuning is set by editing that file; they are what Denoise uses unless its options
// say otherwise. Any other key of the json that differs from the checkpoint's config throws
// "MODEL_DIR/denoiser.json: ..." (a json from another model).
MotionDenoiser LoadDenoiserFolder(const std::string& model_dir);

}  // namespace mdvae
