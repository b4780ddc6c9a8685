// The sizes each Motion-DVAE submodule is built from, PyTorch style (torch::nn::LSTMOptions):
// the widths a module cannot do without in the constructor, in -> out order, the rest as named
// setters. MotionDvae builds them from its DvaeConfig (the *OptionsOf functions), so that a
// submodule never sees the config's training settings (batch, epochs, learning rate), which
// only the trainer's options read.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "config/dvae_config.h"

namespace mdvae {

// d_ini, d_h and d_x (prior/dvae_decoder.h).
struct DvaeDecoderOptions {
  DvaeDecoderOptions(int64_t state_dim, int64_t latent_dim) : state_dim_(state_dim), latent_dim_(latent_dim) {}
  TORCH_ARG(int64_t, state_dim);
  TORCH_ARG(int64_t, latent_dim);
  TORCH_ARG(int64_t, lstm_hidden) = 1024;
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
  // How d_x's output becomes mu_x: "absolute", "offset" or "velocity" (prior/dvae_config.h).
  TORCH_ARG(std::string, decoder_output) = "absolute";
};

// d_z (prior/dvae_decoder.h LatentPrior): from the decoder's hidden state to the next latent.
struct LatentPriorOptions {
  explicit LatentPriorOptions(int64_t latent_dim) : latent_dim_(latent_dim) {}
  TORCH_ARG(int64_t, latent_dim);
  TORCH_ARG(int64_t, lstm_hidden) = 1024;
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
};

// e_ini, e_lat, e_data and e_glob (prior/dvae_encoder.h).
struct DvaeEncoderOptions {
  DvaeEncoderOptions(int64_t state_dim, int64_t latent_dim) : state_dim_(state_dim), latent_dim_(latent_dim) {}
  TORCH_ARG(int64_t, state_dim);
  TORCH_ARG(int64_t, latent_dim);
  TORCH_ARG(int64_t, lstm_hidden) = 1024;
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
  // e_glob also reads r_t = (x_t - mu_x(t-1)) / scale (config posterior_state "residual").
  TORCH_ARG(bool, reads_residual) = false;
};

// The network sizes of a config, each module's share.
DvaeDecoderOptions DecoderOptionsOf(const DvaeConfig& config);
LatentPriorOptions LatentPriorOptionsOf(const DvaeConfig& config);
DvaeEncoderOptions EncoderOptionsOf(const DvaeConfig& config);

}  // namespace mdvae
