// The two networks the unsupervised denoiser adds to Motion-DVAE (seed Sec. 5.1).
//
// InitialStatePredictor, q_omega(x0 | y_{0:T}) = N(mu_omega, diag(exp(logvar_omega))):
//   h_{T+1} = 0,  h_t = r_h(h_{t+1}, s_t)   (anti-causal LSTM over the observation states)
//   [d_mu, logvar] = e_ini(h_0),  mu_omega = s_0 + d_mu
// s_t are the observation states (IK of the noisy joints, or the observed SMPL parameters),
// so the prediction starts from the observed first frame and learns a correction: with no
// clean data that is the natural starting point. (Distinct from the encoder's
// EncoderInitialState, which maps a known x0 to LSTM states.)
//
// NoisePredictor, q_gamma(v_t | z_{1:t}, y_t, x0) = prod_{j,d} IG(alpha, beta):
//   [a, b] = e_b([h^z_t, y_t, m_t]),  alpha = 1 + floor + softplus(a), beta = floor + softplus(b)
// h^z_t is the frozen decoder's hidden state (h^z_0 = d_ini(x0)); m_t is the visibility mask
// (so the network knows a filled value is not data). alpha > 1 keeps E[v] = beta/(alpha-1) finite.
#pragma once

#include <torch/torch.h>

#include "prior/dvae_decoder.h"
#include "prior/mlp.h"

namespace mdvae {

// q_omega's sizes: the state width and its LSTM's units in the constructor (in -> out, the
// order of every options struct here), the head's hidden width as a named setter.
struct InitialStatePredictorOptions {
  InitialStatePredictorOptions(int64_t state_dim, int64_t lstm_hidden)
      : state_dim_(state_dim), lstm_hidden_(lstm_hidden) {}
  TORCH_ARG(int64_t, state_dim);
  TORCH_ARG(int64_t, lstm_hidden);
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
};

class InitialStatePredictorImpl : public torch::nn::Module {
 public:
  explicit InitialStatePredictorImpl(const InitialStatePredictorOptions& options);
  // states [B,T+1,D] -> mu, logvar [B,D] of x0. The LSTM reads
  // normalized_states (the prior's StateNormalizer applied to states, so that
  // cm-scale values do not saturate its gates); the correction adds to s_0.
  GaussianParams forward(const torch::Tensor& states, const torch::Tensor& normalized_states);

 private:
  int64_t state_dim_;
  torch::nn::LSTM lstm_{nullptr};  // "lstm.*"  (r_h)
  Mlp head_{nullptr};              // "head.*"  (e_ini)
};
TORCH_MODULE(InitialStatePredictor);

struct InverseGammaParams {
  torch::Tensor alpha;  // shape, > 1
  torch::Tensor beta;   // scale, > 0
};

// q_gamma's sizes: the decoder's hidden width and the observation width it reads, the head's
// hidden width and the floor of alpha and beta as named setters.
struct NoisePredictorOptions {
  NoisePredictorOptions(int64_t decoder_hidden, int64_t observation_dim)
      : decoder_hidden_(decoder_hidden), observation_dim_(observation_dim) {}
  TORCH_ARG(int64_t, decoder_hidden);
  TORCH_ARG(int64_t, observation_dim);
  TORCH_ARG(int64_t, mlp_hidden) = 1024;
  TORCH_ARG(double, floor) = 0.0;  // alpha = 1 + floor + softplus(a), beta = floor + softplus(b)
};

class NoisePredictorImpl : public torch::nn::Module {
 public:
  explicit NoisePredictorImpl(const NoisePredictorOptions& options);
  // h [B,L,H], y and mask [B,L,O] -> alpha, beta [B,L,O].
  InverseGammaParams forward(const torch::Tensor& h, const torch::Tensor& y,
                             const torch::Tensor& mask);
  // Initialisation: output-layer weights shrunk 100x and biases set so that every
  // (alpha, beta) starts near (max(a0, 1.1 + floor), b0), the noise prior. From the default
  // init (alpha ~ 1.7, beta ~ 0.7: E[1/v] ~ 2.4 cm^-2) the first epochs' huge residuals
  // drove beta up for many epochs before the encoder learnt to fit.
  void StartAt(double a0, double b0);

 private:
  int64_t observation_dim_;
  double floor_;
  Mlp head_{nullptr};  // "head.*"  (e_b)
};
TORCH_MODULE(NoisePredictor);

}  // namespace mdvae
