#include "prior/dvae_encoder.h"

#include "common/error.h"
#include "prior/lstm_arithmetic.h"

namespace mdvae {

DvaeEncoderImpl::DvaeEncoderImpl(const DvaeEncoderOptions& o)
    : latent_dim_(o.latent_dim()), lstm_hidden_(o.lstm_hidden()), reads_residual_(o.reads_residual()) {
  normalizer_ = register_module("normalizer", StateNormalizer(o.state_dim()));
  initial_state_ = register_module(
      "initial_state",
      EncoderInitialState(LstmInitialStateOptions(o.state_dim(), o.lstm_hidden()).mlp_hidden(o.mlp_hidden())));
  latent_lstm_ = register_module("latent_lstm", torch::nn::LSTMCell(o.latent_dim(), o.lstm_hidden()));
  data_lstm_ = register_module(
      "data_lstm",
      torch::nn::LSTM(torch::nn::LSTMOptions(o.state_dim(), o.lstm_hidden()).batch_first(true)));
  posterior_ = register_module(
      "posterior", Mlp(MlpOptions(2 * o.lstm_hidden() + (reads_residual_ ? o.state_dim() : 0), 2 * o.latent_dim())
                       .hidden(o.mlp_hidden())));
}

LstmState DvaeEncoderImpl::Initial(const torch::Tensor& x0) {
  return initial_state_(normalizer_->Normalize(x0));
}

torch::Tensor DvaeEncoderImpl::DataStates(const torch::Tensor& x) {
  // Running forward over the time-reversed sequence makes step t see x_T..x_t;
  // flipping the outputs back puts h^data_t at row t.
  return LstmUnroll(data_lstm_, normalizer_->Normalize(x).flip({1})).flip({1});
}

torch::Tensor DvaeEncoderImpl::PosteriorDataTerm(const torch::Tensor& h_data) {
  return posterior_->FirstLayerPart(h_data, posterior_->in_features() - h_data.size(-1), true);
}

GaussianParams DvaeEncoderImpl::PosteriorStep(const torch::Tensor& h_lat_prev, const torch::Tensor& data_term_t,
                                              const torch::Tensor& residual_t) {
  auto pre = posterior_->FirstLayerPart(h_lat_prev, 0, false) + data_term_t;
  if (reads_residual_) {
    if (!residual_t.defined()) throw Error("DvaeEncoder", "a \"residual\" posterior needs r_t");
    pre = pre + posterior_->FirstLayerPart(residual_t, lstm_hidden_, false);
  }
  auto p = posterior_->FromFirstLayer(pre).split(latent_dim_, -1);
  return {p[0], p[1]};
}

LstmState DvaeEncoderImpl::Step(const torch::Tensor& z_t, const LstmState& state) {
  return LstmCellStep(latent_lstm_, z_t, state);
}

}  // namespace mdvae
