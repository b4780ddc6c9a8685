#include "prior/dvae_decoder.h"

#include "prior/lstm_arithmetic.h"

namespace mdvae {

DvaeDecoderImpl::DvaeDecoderImpl(const DvaeConfig& c)
    : offset_output_(c.offset_output()), velocity_output_(c.velocity_output()) {
  normalizer_ = register_module("normalizer", StateNormalizer(c.state_dim));
  if (velocity_output_) step_normalizer_ = register_module("step_normalizer", StateNormalizer(c.state_dim));
  initial_state_ = register_module(
      "initial_state", DecoderInitialState(c.state_dim, c.mlp_hidden, c.lstm_hidden));
  lstm_ = register_module("lstm", torch::nn::LSTMCell(c.latent_dim, c.lstm_hidden));
  output_ = register_module("output", Mlp(c.lstm_hidden, c.mlp_hidden, c.state_dim));
}

LstmState DvaeDecoderImpl::Initial(const torch::Tensor& x0) {
  return initial_state_(normalizer_->Normalize(x0));
}

LstmState DvaeDecoderImpl::Step(const torch::Tensor& z_t, const LstmState& state) {
  return LstmCellStep(lstm_, z_t, state);
}

torch::Tensor DvaeDecoderImpl::Unroll(const torch::Tensor& z, const LstmState& initial, LstmState* last) {
  return LstmCellUnroll(lstm_, z, initial, last);
}

torch::Tensor DvaeDecoderImpl::Mean(const torch::Tensor& h, const torch::Tensor& x0) {
  if (velocity_output_) {
    // Each step in the training steps' own scale, summed from x0: frame 1 is x0 plus one
    // small step, so the decoder never has to carry x0's value through d_ini and the LSTM.
    const auto steps = step_normalizer_->Denormalize(output_(h));
    return h.dim() == 3 ? x0.unsqueeze(1) + steps.cumsum(1) : x0 + steps;
  }
  if (!offset_output_) return normalizer_->Denormalize(output_(h));
  // The state's own std scales the displacement: unit-scale network outputs, as "absolute".
  const auto start = h.dim() == 3 ? x0.unsqueeze(1) : x0;
  return start + normalizer_->std() * output_(h);
}

torch::Tensor DvaeDecoderImpl::NextMean(const torch::Tensor& h_t, const torch::Tensor& previous_mean,
                                        const torch::Tensor& x0) {
  if (velocity_output_) return previous_mean + step_normalizer_->Denormalize(output_(h_t));
  return Mean(h_t, x0);  // the other forms read h_t (and x0) alone
}

torch::Tensor DvaeDecoderImpl::StepScale() const {
  return velocity_output_ ? step_normalizer_->std() : normalizer_->std();
}

LatentPriorImpl::LatentPriorImpl(const DvaeConfig& c) : latent_dim_(c.latent_dim) {
  head_ = register_module("head", Mlp(c.lstm_hidden, c.mlp_hidden, 2 * c.latent_dim));
}

GaussianParams LatentPriorImpl::forward(const torch::Tensor& h) {
  auto p = head_(h).split(latent_dim_, -1);
  return {p[0], p[1]};
}

}  // namespace mdvae
