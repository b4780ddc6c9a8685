#include "denoise/denoiser_networks.h"

#include <algorithm>
#include <cmath>

#include "prior/lstm_arithmetic.h"

namespace mdvae {

InitialStatePredictorImpl::InitialStatePredictorImpl(const InitialStatePredictorOptions& o)
    : state_dim_(o.state_dim()) {
  lstm_ = register_module(
      "lstm", torch::nn::LSTM(torch::nn::LSTMOptions(o.state_dim(), o.lstm_hidden()).batch_first(true)));
  head_ = register_module("head", Mlp(MlpOptions(o.lstm_hidden(), 2 * o.state_dim()).hidden(o.mlp_hidden())));
}

GaussianParams InitialStatePredictorImpl::forward(const torch::Tensor& states,
                                                  const torch::Tensor& normalized_states) {
  // Reversed in time, the LSTM's last output is h_0, which has read s_T .. s_0.
  const auto reversed = normalized_states.flip({1});
  const auto out = LstmUnroll(lstm_, reversed);
  const auto h0 = out.select(1, out.size(1) - 1);
  const auto head = head_->forward(h0);
  GaussianParams p;
  p.mu = states.select(1, 0) + head.narrow(-1, 0, state_dim_);
  p.logvar = head.narrow(-1, state_dim_, state_dim_);
  return p;
}

NoisePredictorImpl::NoisePredictorImpl(const NoisePredictorOptions& o)
    : observation_dim_(o.observation_dim()), floor_(o.floor()) {
  head_ = register_module("head", Mlp(MlpOptions(o.decoder_hidden() + 2 * o.observation_dim(),
                                                 2 * o.observation_dim())
                                          .hidden(o.mlp_hidden())));
}

void NoisePredictorImpl::StartAt(double a0, double b0) {
  // softplus^-1(u) = log(exp(u) - 1)
  const auto inverse_softplus = [](double u) { return std::log(std::expm1(u)); };
  const double a = inverse_softplus(std::max(a0 - 1.0 - floor_, 0.1));
  const double b = inverse_softplus(std::max(b0 - floor_, 1e-3));
  torch::NoGradGuard no_grad;
  auto params = head_->named_parameters();
  params["output.weight"].mul_(0.01);
  auto bias = params["output.bias"];
  bias.narrow(0, 0, observation_dim_).fill_(a);
  bias.narrow(0, observation_dim_, observation_dim_).fill_(b);
}

InverseGammaParams NoisePredictorImpl::forward(const torch::Tensor& h, const torch::Tensor& y,
                                               const torch::Tensor& mask) {
  const auto out = head_->forward(torch::cat({h, y, mask}, -1));
  InverseGammaParams p;
  p.alpha = 1.0 + floor_ + torch::softplus(out.narrow(-1, 0, observation_dim_));
  p.beta = floor_ + torch::softplus(out.narrow(-1, observation_dim_, observation_dim_));
  return p;
}

}  // namespace mdvae
