// A denoiser model folder loaded for regression without LibTorch: the configs (the
// checkpoint's, with MODEL_DIR/denoiser.json's inference settings, config/model_folder.h) and
// the lean regression network (nn/regression_network.h) built straight from the checkpoint's
// float32 weights ("model/<parameter name>" keys, denoise/denoiser_checkpoint.h).
#pragma once

#include <memory>
#include <string>

#include "config/denoiser_config.h"
#include "config/dvae_config.h"
#include "nn/regression_network.h"

namespace mdvae {

struct RuntimeModel {
  std::string dir;         // MODEL_DIR
  std::string checkpoint;  // the .npz read
  DvaeConfig prior;
  DenoiserConfig config;   // denoiser.json's inference settings taken over
  std::shared_ptr<const RegressionNetwork> network;
};

// Throws "<MODEL_DIR>: no best.npz or checkpoint.npz ...", the json's mismatch
// (FolderDenoiserConfig), "<checkpoint>: missing key 'prior_config'" and "<checkpoint>: not a
// regression denoiser checkpoint (...)" for missing or mis-sized weights; refuses a model of
// SMPL-parameter observations (the runtime reads joint observations).
RuntimeModel LoadRuntimeModel(const std::string& model_dir);

}  // namespace mdvae
