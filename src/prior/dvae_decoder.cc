#include "prior/dvae_decoder.h"

#include "prior/lstm_arithmetic.h"

namespace mdvae {

DvaeDecoderImpl::DvaeDecoderImpl(const DvaeDecoderOptions& o)
    : offset_output_(o.decoder_output() == "offset"), velocity_output_(o.decoder_output() == "velocity") {
  normalizer_ = register_module("normalizer", StateNormalizer(o.state_dim()));
  if (velocity_output_) step_normalizer_ = register_module("step_normalizer", StateNormalizer(o.state_dim()));
  initial_state_ = register_module(
      "initial_state",
      DecoderInitialState(LstmInitialStateOptions(o.state_dim(), o.lstm_hidden()).mlp_hidden(o.mlp_hidden())));
  lstm_ = register_module("lstm", torch::nn::LSTMCell(o.latent_dim(), o.lstm_hidden()));
  output_ = register_module("output", Mlp(MlpOptions(o.lstm_hidden(), o.state_dim()).hidden(o.mlp_hidden())));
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

LatentPriorImpl::LatentPriorImpl(const LatentPriorOptions& o) : latent_dim_(o.latent_dim()) {
  head_ = register_module("head", Mlp(MlpOptions(o.lstm_hidden(), 2 * o.latent_dim()).hidden(o.mlp_hidden())));
}

GaussianParams LatentPriorImpl::forward(const torch::Tensor& h) {
  auto p = head_(h).split(latent_dim_, -1);
  return {p[0], p[1]};
}

}  // namespace mdvae
