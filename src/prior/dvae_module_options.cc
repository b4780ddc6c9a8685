#include "prior/dvae_module_options.h"

namespace mdvae {

DvaeDecoderOptions DecoderOptionsOf(const DvaeConfig& c) {
  return DvaeDecoderOptions(c.state_dim, c.latent_dim)
      .lstm_hidden(c.lstm_hidden)
      .mlp_hidden(c.mlp_hidden)
      .decoder_output(c.decoder_output);
}

LatentPriorOptions LatentPriorOptionsOf(const DvaeConfig& c) {
  return LatentPriorOptions(c.latent_dim).lstm_hidden(c.lstm_hidden).mlp_hidden(c.mlp_hidden);
}

DvaeEncoderOptions EncoderOptionsOf(const DvaeConfig& c) {
  return DvaeEncoderOptions(c.state_dim, c.latent_dim)
      .lstm_hidden(c.lstm_hidden)
      .mlp_hidden(c.mlp_hidden)
      .reads_residual(c.posterior_reads_residual());
}

}  // namespace mdvae
