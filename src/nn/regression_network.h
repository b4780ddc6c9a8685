// The fine-tuned denoiser's regression-mode forward pass (seed Sec. 4: posterior means of x0
// and z, decoder means, q_gamma) without LibTorch ops: MotionDenoiser::Forward(batch, false)
// on float32 copies of its weights (nn/inference_layers.h), every buffer laid out time-major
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
// Immutable after construction: threads may share one. LibTorch-free: built from plain
// float32 weights (nn/weight_array.h) by name, the checkpoint's parameter names less
// "model/"; denoise/internal/regression_network.h builds it from a MotionDenoiser and wraps its
// buffers as DenoiserOutput tensors, the runtime reads the weights from the .npz.
#pragma once

#include <cstdint>
#include <vector>

#include "config/denoiser_config.h"
#include "config/dvae_config.h"
#include "nn/inference_layers.h"

namespace mdvae {

// The sizes and forms the network is built for.
struct RegressionNetworkConfig {
  int64_t state_dim = 0, latent_dim = 0, hidden = 0, observation_dim = 0;
  bool offset_output = false, velocity_output = false;    // DvaeConfig::decoder_output
  bool chain_on_decoder = false, reads_residual = false;  // DvaeConfig::posterior_state
  double alpha_floor = 0.0;                               // DenoiserConfig::alpha_floor
};
RegressionNetworkConfig RegressionNetworkConfigOf(const DvaeConfig& prior, const DenoiserConfig& denoiser);

// One Forward's outputs, batch-major (row b of [B, steps, width] starts at b * steps * width),
// the DenoiserOutput fields regression reads.
struct RegressionOutputs {
  int64_t batch = 0, length = 0;  // B windows of L = T + 1 frames
  std::vector<float> x0, x0_logvar;  // [B, D] q_omega's mean and log-variance of x0
  std::vector<float> z, logvar_q;    // [B, T, Z] posterior means (= z) and log-variances
  std::vector<float> mu_x;           // [B, T, D] decoded means of frames 1..T
  std::vector<float> h;              // [B, L, H] decoder states h_0..h_T
  std::vector<float> alpha, beta;    // [B, L, O] q_gamma's inverse-gamma parameters
};

class RegressionNetwork {
 public:
  // Copies the weights it needs from `weights` (throws mdvae::Error naming a missing one).
  RegressionNetwork(const NamedWeights& weights, const RegressionNetworkConfig& config);

  // states [B, L, D], y and mask [B, L, O], batch-major float32, L >= 2 (checked by the
  // caller). threads > 1: every layer split between the members of SharedThreadTeam(threads)
  // (common/thread_team.h), for one clip's latency; the caller keeps OpenBLAS at one thread
  // then. One thread for batched work, where whole pipelines run side by side instead.
  RegressionOutputs Forward(const float* states, const float* y, const float* mask, int64_t batch, int64_t length,
                            int threads = 1) const;

  // Every layer's one-row products on half-precision weights from then on
  // (InferenceLinear::UseHalfPrecisionForOneRow): what a forward pass of one window (batch 1,
  // a streamed frame) spends its time on, since each of its ~120 recurrent steps reads a whole
  // weight matrix. Batches of more windows are unchanged.
  void UseHalfPrecisionForOneRow();

  const RegressionNetworkConfig& config() const { return config_; }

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

  RegressionNetworkConfig config_;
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

}  // namespace mdvae
