// The fine-tuned denoiser's regression-mode forward pass (seed Sec. 4: posterior means of x0
// and z, decoder means, q_gamma) without LibTorch ops: MotionDenoiser::Forward(batch, false)
// on float32 copies of its weights (prior/inference_layers.h), every buffer laid out time-major
// so that one step's rows are contiguous. Same arithmetic, same order of steps:
//   q_omega  r_h over the decoder-normalised states reversed, e_ini head -> x0 = s_0 + d_mu
//   q_phi    e_data over the encoder-normalised s_{1:T} reversed; e_ini(x0) -> h^lat_0;
//            for t: [mu, logvar] = e_glob([h^lat_{t-1}, h^data_t]), z_t = mu, h^lat_t = e_lat
//            (posterior_state "decoder": the chain is the decoder's d_ini(x0) -> h_0, d_h;
//             "residual": e_glob also reads r_t = (s_t - mu_x(t-1)) / scale, mu_x along the chain)
//   decoder  d_ini(x0) -> h_0, d_h over z (or the chain's h_t), d_x -> mu_x (every form)
//   q_gamma  e_b([h_t, y_t, m_t]) -> alpha, beta
// The latent prior d_z is not evaluated (regression does not use it): mu_p and logvar_p stay
// undefined. Why: a 1-s clip's forward is ~600 dependent small layer calls, and LibTorch's
// per-call dispatch and allocation cost more than their arithmetic (denoising.md "Speed").
// Immutable after construction: threads may share one.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "denoise/motion_denoiser.h"
#include "prior/inference_layers.h"

namespace mdvae {

class RegressionNetwork {
 public:
  // Copies the weights of `model` (its parameters and buffers by checkpoint name).
  explicit RegressionNetwork(const MotionDenoiserImpl& model);

  // batch as MotionDenoiser::Forward; returns its fields with sample = false except mu_p,
  // logvar_p (undefined) and x0_sample (= x0.mu). Throws mdvae::Error on wrong shapes.
  // threads > 1: every layer split between the members of SharedThreadTeam(threads)
  // (common/thread_team.h), for one clip's latency; the caller keeps OpenBLAS at one thread
  // then. One thread for batched work, where whole pipelines run side by side instead.
  DenoiserOutput Forward(const DenoiserBatch& batch, int threads = 1) const;

 private:
  struct Buffers;
  void RunPhases(Buffers& buffers, const WorkShare& share) const;
  // The posterior chain and the decoder's LSTM: fill posterior and h_all (h_0 .. h_T), on
  // e_lat ("encoder") or on the decoder's own recurrence ("decoder", "residual").
  void RunEncoderChain(Buffers& buffers, const WorkShare& share) const;
  void RunDecoderChain(Buffers& buffers, const WorkShare& share) const;
  // One clip's d_x output row [D] -> its mu_x(t) in place, by the decoder form: `previous` is
  // mu_x(t-1) (x0 for t = 1, read by "velocity" only), x0 is read by "offset" only.
  void MeanRow(float* row, const float* previous, const float* x0) const;

  int64_t state_dim_, latent_dim_, hidden_, observation_dim_;
  bool offset_output_;
  bool velocity_output_;
  bool chain_on_decoder_, reads_residual_;  // posterior_state "decoder" / "residual"
  float alpha_floor_;
  std::vector<float> decoder_mean_, decoder_std_, encoder_mean_, encoder_std_;
  std::vector<float> step_mean_, step_std_;  // "velocity" decoders only
  // q_omega
  InferenceLstm initial_lstm_;
  InferenceMlp initial_head_;
  // q_phi
  InferenceMlp encoder_initial_;
  InferenceLstm data_lstm_, latent_lstm_;
  InferenceMlp posterior_;
  InferenceLinear posterior_latent_part_, posterior_data_part_;
  InferenceLinear posterior_residual_part_;  // "residual" only: e_glob's columns [H, H + D)
  // decoder
  InferenceMlp decoder_initial_;
  InferenceLstm decoder_lstm_;
  InferenceMlp decoder_output_;
  // q_gamma
  InferenceMlp noise_head_;
};

// The RegressionNetwork of a model, built on first use and rebuilt when any of the model's
// parameters or buffers changed since: their storage and version counters (bumped by every
// in-place write: optimiser steps, checkpoint loads) are compared on each Get (~1 us).
class RegressionNetworkCache {
 public:
  std::shared_ptr<const RegressionNetwork> Get(const MotionDenoiserImpl& model);

 private:
  std::mutex mutex_;
  std::vector<std::pair<const void*, int64_t>> fingerprint_;
  std::shared_ptr<const RegressionNetwork> network_;
};

}  // namespace mdvae
