#include "prior/dvae_encoder.h"

namespace mdvae {

DvaeEncoderImpl::DvaeEncoderImpl(const DvaeConfig& c) : latent_dim_(c.latent_dim) {
  normalizer_ = register_module("normalizer", StateNormalizer(c.state_dim));
  initial_state_ = register_module(
      "initial_state", EncoderInitialState(c.state_dim, c.mlp_hidden, c.lstm_hidden));
  latent_lstm_ = register_module("latent_lstm", torch::nn::LSTMCell(c.latent_dim, c.lstm_hidden));
  data_lstm_ = register_module(
      "data_lstm",
      torch::nn::LSTM(torch::nn::LSTMOptions(c.state_dim, c.lstm_hidden).batch_first(true)));
  posterior_ = register_module("posterior", Mlp(2 * c.lstm_hidden, c.mlp_hidden, 2 * c.latent_dim));
}

LstmState DvaeEncoderImpl::Initial(const torch::Tensor& x0) {
  return initial_state_(normalizer_->Normalize(x0));
}

torch::Tensor DvaeEncoderImpl::DataStates(const torch::Tensor& x) {
  // Running forward over the time-reversed sequence makes step t see x_T..x_t;
  // flipping the outputs back puts h^data_t at row t.
  auto out = std::get<0>(data_lstm_(normalizer_->Normalize(x).flip({1})));
  return out.flip({1});
}

GaussianParams DvaeEncoderImpl::Posterior(const torch::Tensor& h_lat_prev,
                                          const torch::Tensor& h_data_t) {
  auto p = posterior_(torch::cat({h_lat_prev, h_data_t}, -1)).split(latent_dim_, -1);
  return {p[0], p[1]};
}

LstmState DvaeEncoderImpl::Step(const torch::Tensor& z_t, const LstmState& state) {
  auto [h, c] = latent_lstm_(z_t, std::make_tuple(state.h, state.c));
  return {h, c};
}

}  // namespace mdvae
