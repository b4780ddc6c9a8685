#include "nn/regression_network.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/error.h"

namespace mdvae {
namespace {

using Buffer = std::vector<float>;

// [B, steps, width] batch-major -> time-major [steps * B, width].
Buffer TimeMajor(const float* x, int64_t batch, int64_t steps, int64_t width) {
  Buffer out(static_cast<size_t>(batch * steps * width));
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t t = 0; t < steps; ++t) std::copy_n(x + (b * steps + t) * width, width, &out[(t * batch + b) * width]);
  }
  return out;
}

// time-major [steps * B, width] -> batch-major [B, steps, width]; columns [first, first +
// columns) of each row only when columns >= 0.
Buffer BatchMajor(const float* data, int64_t steps, int64_t batch, int64_t width, int64_t first = 0,
                  int64_t columns = -1) {
  const int64_t w = columns < 0 ? width : columns;
  Buffer out(static_cast<size_t>(batch * steps * w));
  for (int64_t b = 0; b < batch; ++b) {
    for (int64_t t = 0; t < steps; ++t) std::copy_n(data + (t * batch + b) * width + first, w, &out[(b * steps + t) * w]);
  }
  return out;
}

// (x - mean) / std per column over rows of width mean.size().
Buffer Normalised(const float* x, int64_t rows, const Buffer& mean, const Buffer& std) {
  const int64_t D = static_cast<int64_t>(mean.size());
  Buffer out(static_cast<size_t>(rows * D));
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t d = 0; d < D; ++d) out[r * D + d] = (x[r * D + d] - mean[d]) / std[d];
  }
  return out;
}

// torch::softplus with its default threshold 20.
float Softplus(float x) { return x > 20.0f ? x : std::log1p(std::exp(x)); }

InferenceLstm LstmNamed(const NamedWeights& t, const std::string& prefix, const std::string& suffix) {
  return InferenceLstm(WeightNamed(t, prefix + "weight_ih" + suffix), WeightNamed(t, prefix + "weight_hh" + suffix),
                       WeightNamed(t, prefix + "bias_ih" + suffix), WeightNamed(t, prefix + "bias_hh" + suffix));
}

Buffer FloatVector(const WeightArray& a) { return a.ToVector(); }

}  // namespace

RegressionNetworkConfig RegressionNetworkConfigOf(const DvaeConfig& prior, const DenoiserConfig& denoiser) {
  RegressionNetworkConfig c;
  c.state_dim = prior.state_dim;
  c.latent_dim = prior.latent_dim;
  c.hidden = prior.lstm_hidden;
  c.observation_dim = denoiser.observation_dim;
  c.offset_output = prior.offset_output();
  c.velocity_output = prior.velocity_output();
  c.chain_on_decoder = prior.posterior_from_decoder();
  c.reads_residual = prior.posterior_reads_residual();
  c.alpha_floor = denoiser.alpha_floor;
  return c;
}

RegressionNetwork::RegressionNetwork(const NamedWeights& t, const RegressionNetworkConfig& c) : config_(c) {
  state_dim_ = c.state_dim;
  latent_dim_ = c.latent_dim;
  hidden_ = c.hidden;
  observation_dim_ = c.observation_dim;
  offset_output_ = c.offset_output;
  velocity_output_ = c.velocity_output;
  chain_on_decoder_ = c.chain_on_decoder;
  reads_residual_ = c.reads_residual;
  alpha_floor_ = static_cast<float>(c.alpha_floor);
  decoder_mean_ = FloatVector(WeightNamed(t, "dvae.decoder.normalizer.mean"));
  decoder_std_ = FloatVector(WeightNamed(t, "dvae.decoder.normalizer.std"));
  if (velocity_output_) {
    step_mean_ = FloatVector(WeightNamed(t, "dvae.decoder.step_normalizer.mean"));
    step_std_ = FloatVector(WeightNamed(t, "dvae.decoder.step_normalizer.std"));
  }
  encoder_mean_ = FloatVector(WeightNamed(t, "dvae.encoder.normalizer.mean"));
  encoder_std_ = FloatVector(WeightNamed(t, "dvae.encoder.normalizer.std"));
  initial_lstm_ = LstmNamed(t, "initial_state.lstm.", "_l0");
  initial_head_ = InferenceMlp(t, "initial_state.head.");
  encoder_initial_ = InferenceMlp(t, "dvae.encoder.initial_state.mlp.");
  data_lstm_ = LstmNamed(t, "dvae.encoder.data_lstm.", "_l0");
  latent_lstm_ = LstmNamed(t, "dvae.encoder.latent_lstm.", "");
  posterior_ = InferenceMlp(t, "dvae.encoder.posterior.");
  // e_glob's input is [h_{t-1} (H), r_t (D, "residual" only), h^data_t (H)].
  const int64_t residual_width = reads_residual_ ? state_dim_ : 0;
  posterior_latent_part_ = posterior_.FirstLayerPart(0, hidden_, false);
  if (reads_residual_) posterior_residual_part_ = posterior_.FirstLayerPart(hidden_, residual_width, false);
  posterior_data_part_ = posterior_.FirstLayerPart(hidden_ + residual_width, hidden_, true);
  decoder_initial_ = InferenceMlp(t, "dvae.decoder.initial_state.mlp.");
  decoder_lstm_ = LstmNamed(t, "dvae.decoder.lstm.", "");
  decoder_output_ = InferenceMlp(t, "dvae.decoder.output.");
  noise_head_ = InferenceMlp(t, "noise.head.");
  // The buffers of Forward are sized from the config: weights of other sizes (a checkpoint
  // of another network) are refused here rather than read out of bounds there.
  const int64_t D = state_dim_, Z = latent_dim_, H = hidden_, O = observation_dim_;
  const auto check = [](const char* name, int64_t in, int64_t out, int64_t want_in, int64_t want_out) {
    if (in != want_in || out != want_out) {
      throw MakeError("inference network", "'", name, "' maps ", in, " -> ", out, " values, the config says ", want_in,
                      " -> ", want_out);
    }
  };
  check("initial_state.lstm", initial_lstm_.in(), initial_lstm_.hidden(), D, H);
  check("initial_state.head", initial_head_.in(), initial_head_.out(), H, 2 * D);
  check("dvae.encoder.initial_state.mlp", encoder_initial_.in(), encoder_initial_.out(), D, 2 * H);
  check("dvae.encoder.data_lstm", data_lstm_.in(), data_lstm_.hidden(), D, H);
  check("dvae.encoder.latent_lstm", latent_lstm_.in(), latent_lstm_.hidden(), Z, H);
  check("dvae.encoder.posterior", posterior_.in(), posterior_.out(), 2 * H + residual_width, 2 * Z);
  check("dvae.decoder.initial_state.mlp", decoder_initial_.in(), decoder_initial_.out(), D, 2 * H);
  check("dvae.decoder.lstm", decoder_lstm_.in(), decoder_lstm_.hidden(), Z, H);
  check("dvae.decoder.output", decoder_output_.in(), decoder_output_.out(), H, D);
  check("noise.head", noise_head_.in(), noise_head_.out(), H + 2 * O, 2 * O);
  for (const Buffer* v : {&decoder_mean_, &decoder_std_, &encoder_mean_, &encoder_std_}) {
    if (static_cast<int64_t>(v->size()) != D) throw MakeError("inference network", "a normalizer has ", v->size(), " entries, not ", D);
  }
  if (velocity_output_ && (static_cast<int64_t>(step_mean_.size()) != D || static_cast<int64_t>(step_std_.size()) != D)) {
    throw MakeError("inference network", "the step normalizer must have ", D, " entries");
  }
}

void RegressionNetwork::UseHalfPrecisionForOneRow() {
  for (InferenceLstm* l : {&initial_lstm_, &data_lstm_, &latent_lstm_, &decoder_lstm_}) l->UseHalfPrecisionForOneRow();
  for (InferenceMlp* m : {&initial_head_, &encoder_initial_, &posterior_, &decoder_initial_, &decoder_output_, &noise_head_}) {
    m->UseHalfPrecisionForOneRow();
  }
  posterior_latent_part_.UseHalfPrecisionForOneRow();
  posterior_data_part_.UseHalfPrecisionForOneRow();
  if (reads_residual_) posterior_residual_part_.UseHalfPrecisionForOneRow();
}

// Every buffer of one Forward, time-major (row t * B + b), allocated before the team starts.
struct RegressionNetwork::Buffers {
  int64_t B, L, T;
  Buffer states, decoder_in, encoder_in, y, mask;
  Buffer gates, h, h_next, c;                    // LSTM work
  Buffer first, second;                          // MLP work
  Buffer x0_head, x0, x0_logvar, x0_encoder, x0_decoder, lstm_init;
  Buffer h_data, data_terms, pre, posterior;     // posterior: [T * B, 2Z] = [mu | logvar]
  Buffer h_all, mu_x, noise_in, noise_out, alpha, beta;
  Buffer chain_mean, residual, step_out;         // [B, D] each: mu_x(t-1), r_t, d_x(h_t)
};

RegressionOutputs RegressionNetwork::Forward(const float* states, const float* y, const float* mask, int64_t batch,
                                             int64_t length, int threads) const {
  const int64_t B = batch, L = length, T = L - 1;
  const int64_t D = state_dim_, Z = latent_dim_, H = hidden_, O = observation_dim_, G = 4 * H;
  Buffers w;
  w.B = B;
  w.L = L;
  w.T = T;
  w.states = TimeMajor(states, B, L, D);
  w.decoder_in = Normalised(w.states.data(), L * B, decoder_mean_, decoder_std_);
  w.encoder_in = Normalised(w.states.data() + B * D, T * B, encoder_mean_, encoder_std_);
  w.y = TimeMajor(y, B, L, O);
  w.mask = TimeMajor(mask, B, L, O);
  const auto rows = [](int64_t n) { return Buffer(static_cast<size_t>(n)); };
  int64_t widest = 0;
  for (const InferenceMlp* m : {&initial_head_, &encoder_initial_, &posterior_, &decoder_initial_, &decoder_output_,
                                &noise_head_}) {
    widest = std::max(widest, m->hidden());
  }
  w.gates = rows(L * B * G);
  w.h = Buffer(static_cast<size_t>(B * H), 0.0f);
  w.h_next = rows(B * H);
  w.c = Buffer(static_cast<size_t>(B * H), 0.0f);
  w.first = rows(L * B * widest);
  w.second = rows(L * B * widest);
  w.x0_head = rows(B * 2 * D);
  w.x0 = rows(B * D);
  w.x0_logvar = rows(B * D);
  w.x0_encoder = rows(B * D);
  w.x0_decoder = rows(B * D);
  w.lstm_init = rows(B * 2 * H);
  w.h_data = rows(T * B * H);
  w.data_terms = rows(T * B * posterior_.hidden());
  w.pre = rows(B * posterior_.hidden());
  w.posterior = rows(T * B * 2 * Z);
  w.h_all = rows(L * B * H);
  w.mu_x = rows(T * B * D);
  if (reads_residual_) {
    w.chain_mean = rows(B * D);
    w.residual = rows(B * D);
    w.step_out = rows(B * D);
  }
  w.noise_in = rows(L * B * (H + 2 * O));
  w.noise_out = rows(L * B * 2 * O);
  w.alpha = rows(L * B * O);
  w.beta = rows(L * B * O);

  if (threads <= 1) {
    RunPhases(w, WorkShare{});
  } else {
    ThreadTeam& team = SharedThreadTeam(threads);
    team.Run([&](int rank) { RunPhases(w, WorkShare{rank, team.size(), &team}); });
  }

  RegressionOutputs out;
  out.batch = B;
  out.length = L;
  out.x0 = std::move(w.x0);
  out.x0_logvar = std::move(w.x0_logvar);
  out.z = BatchMajor(w.posterior.data(), T, B, 2 * Z, 0, Z);
  out.logvar_q = BatchMajor(w.posterior.data(), T, B, 2 * Z, Z, Z);
  out.mu_x = BatchMajor(w.mu_x.data(), T, B, D);
  out.h = BatchMajor(w.h_all.data(), L, B, H);
  out.alpha = BatchMajor(w.alpha.data(), L, B, O);
  out.beta = BatchMajor(w.beta.data(), L, B, O);
  return out;
}

void RegressionNetwork::RunPhases(Buffers& w, const WorkShare& share) const {
  const int64_t B = w.B, L = w.L, T = w.T;
  const int64_t D = state_dim_, H = hidden_, O = observation_dim_, G = 4 * H;
  const bool lead = share.rank == 0;  // does the small serial copies
  // (h, h_next) ping-pong: with several members, one may still read h_prev while another writes.
  float* h = w.h.data();
  float* h_next = w.h_next.data();

  // q_omega: r_h from zero states over s_T .. s_0; its last output h_0 feeds e_ini.
  initial_lstm_.InputGates(w.decoder_in.data(), L * B, D, w.gates.data(), share);
  for (int64_t t = L - 1; t >= 0; --t) {
    initial_lstm_.Step(h, w.c.data(), &w.gates[t * B * G], B, h_next, w.c.data(), share);
    std::swap(h, h_next);
  }
  initial_head_.Forward(h, B, w.x0_head.data(), w.first.data(), w.second.data(), share);
  if (lead) {
    for (int64_t b = 0; b < B; ++b) {
      for (int64_t d = 0; d < D; ++d) {
        w.x0[b * D + d] = w.states[b * D + d] + w.x0_head[b * 2 * D + d];
        w.x0_logvar[b * D + d] = w.x0_head[b * 2 * D + D + d];
        w.x0_encoder[b * D + d] = (w.x0[b * D + d] - encoder_mean_[d]) / encoder_std_[d];
        w.x0_decoder[b * D + d] = (w.x0[b * D + d] - decoder_mean_[d]) / decoder_std_[d];
      }
    }
    std::fill(w.c.begin(), w.c.end(), 0.0f);
  }
  share.Sync();

  // q_phi's data LSTM: h^data_t has read x_T .. x_t (rows t - 1 of h_data); zero start.
  data_lstm_.InputGates(w.encoder_in.data(), T * B, D, w.gates.data(), share);
  for (int64_t t = T - 1; t >= 0; --t) {
    const float* prev = t + 1 < T ? &w.h_data[(t + 1) * B * H] : h;
    if (t + 1 == T && lead) std::fill(h, h + B * H, 0.0f);
    if (t + 1 == T) share.Sync();
    data_lstm_.Step(prev, w.c.data(), &w.gates[t * B * G], B, &w.h_data[t * B * H], w.c.data(), share);
  }

  // h^data's share of e_glob's first layer for all t at once (each member its own columns);
  // the chain adds the rest per t.
  const int64_t M = posterior_.hidden();
  const auto [m0, m1] = posterior_.HiddenRange(share);
  posterior_data_part_.ApplyOutputs(w.h_data.data(), T * B, H, w.data_terms.data(), M, false, m0, m1);
  // The chain (fills posterior and h_all = h_0 .. h_T), then d_x -> mu_x (rows t of h_all are h_t).
  if (chain_on_decoder_) {
    RunDecoderChain(w, share);
  } else {
    RunEncoderChain(w, share);
  }
  decoder_output_.Forward(&w.h_all[B * H], T * B, w.mu_x.data(), w.first.data(), w.second.data(), share);
  if (velocity_output_) {
    // A running sum over time: split over clips, not rows, so one thread owns each sum.
    const auto [b0, b1] = share.Range(B);
    for (int64_t b = b0; b < b1; ++b) {
      const float* previous = &w.x0[b * D];
      for (int64_t t = 0; t < T; ++t) {
        float* row = &w.mu_x[(t * B + b) * D];
        MeanRow(row, previous, &w.x0[b * D]);
        previous = row;
      }
    }
  } else {
    const auto [r0, r1] = share.Range(T * B);
    for (int64_t r = r0; r < r1; ++r) MeanRow(&w.mu_x[r * D], nullptr, &w.x0[(r % B) * D]);
  }

  // q_gamma: e_b([h_t, y_t, m_t]) for t = 0..T.
  const int64_t E = H + 2 * O;
  const auto [n0, n1] = share.Range(L * B);
  for (int64_t r = n0; r < n1; ++r) {
    std::copy_n(&w.h_all[r * H], H, &w.noise_in[r * E]);
    std::copy_n(&w.y[r * O], O, &w.noise_in[r * E + H]);
    std::copy_n(&w.mask[r * O], O, &w.noise_in[r * E + H + O]);
  }
  share.Sync();
  noise_head_.Forward(w.noise_in.data(), L * B, w.noise_out.data(), w.first.data(), w.second.data(), share);
  for (int64_t r = n0; r < n1; ++r) {
    for (int64_t o = 0; o < O; ++o) {
      w.alpha[r * O + o] = 1.0f + alpha_floor_ + Softplus(w.noise_out[r * 2 * O + o]);
      w.beta[r * O + o] = alpha_floor_ + Softplus(w.noise_out[r * 2 * O + O + o]);
    }
  }
}

void RegressionNetwork::MeanRow(float* row, const float* previous, const float* x0) const {
  const int64_t D = state_dim_;
  if (velocity_output_) {
    for (int64_t d = 0; d < D; ++d) row[d] = previous[d] + step_mean_[d] + step_std_[d] * row[d];
  } else {
    for (int64_t d = 0; d < D; ++d) row[d] = (offset_output_ ? x0[d] : decoder_mean_[d]) + decoder_std_[d] * row[d];
  }
}

// MotionDvae::InferLatents with posterior_state "encoder": h^lat_0 = e_ini(x0), e_lat steps;
// then the decoder's own pass over the z found. Called with data_terms complete in this
// member's columns of e_glob's first layer.
void RegressionNetwork::RunEncoderChain(Buffers& w, const WorkShare& share) const {
  const int64_t B = w.B, T = w.T;
  const int64_t Z = latent_dim_, H = hidden_, G = 4 * H, M = posterior_.hidden();
  const bool lead = share.rank == 0;
  const auto [m0, m1] = posterior_.HiddenRange(share);
  // (h, h_next) ping-pong: with several members, one may still read h_prev while another writes.
  float* h = w.h.data();
  float* h_next = w.h_next.data();
  encoder_initial_.Forward(w.x0_encoder.data(), B, w.lstm_init.data(), w.first.data(), w.second.data(), share);
  if (lead) {
    for (int64_t b = 0; b < B; ++b) {
      std::copy_n(&w.lstm_init[b * 2 * H], H, &h[b * H]);
      std::copy_n(&w.lstm_init[b * 2 * H + H], H, &w.c[b * H]);
    }
  }
  share.Sync();
  for (int64_t t = 0; t < T; ++t) {
    // This member's columns of the first layer: the data term, plus h^lat's product.
    for (int64_t b = 0; b < B; ++b) {
      std::copy(&w.data_terms[(t * B + b) * M + m0], &w.data_terms[(t * B + b) * M + m1], &w.pre[b * M + m0]);
    }
    posterior_latent_part_.ApplyOutputs(h, B, H, w.pre.data(), M, true, m0, m1);
    float* q = &w.posterior[t * B * 2 * Z];
    posterior_.FromFirstLayer(w.pre.data(), B, q, w.second.data(), share);
    if (t + 1 < T) {  // h^lat_T is never used
      latent_lstm_.Step(h, w.c.data(), w.gates.data(), B, h_next, w.c.data(), share, q, 2 * Z);
      std::swap(h, h_next);
    }
  }

  // Decoder: h_0 = d_ini(x0), then d_h over z_1..z_T (rows t of h_all are h_t).
  decoder_initial_.Forward(w.x0_decoder.data(), B, w.lstm_init.data(), w.first.data(), w.second.data(), share);
  if (lead) {
    for (int64_t b = 0; b < B; ++b) {
      std::copy_n(&w.lstm_init[b * 2 * H], H, &w.h_all[b * H]);
      std::copy_n(&w.lstm_init[b * 2 * H + H], H, &w.c[b * H]);
    }
  }
  share.Sync();
  decoder_lstm_.InputGates(w.posterior.data(), T * B, 2 * Z, w.gates.data(), share);
  for (int64_t t = 1; t <= T; ++t) {
    decoder_lstm_.Step(&w.h_all[(t - 1) * B * H], w.c.data(), &w.gates[(t - 1) * B * G], B, &w.h_all[t * B * H],
                       w.c.data(), share);
  }
}

// MotionDvae::InferLatents with posterior_state "decoder" or "residual": the chain's state is
// the frozen decoder's own h_t, so its steps are the decoder phase's too (stepped on to h_T).
// Called with data_terms complete in this member's columns of e_glob's first layer.
void RegressionNetwork::RunDecoderChain(Buffers& w, const WorkShare& share) const {
  const int64_t B = w.B, T = w.T;
  const int64_t D = state_dim_, Z = latent_dim_, H = hidden_, M = posterior_.hidden();
  const bool lead = share.rank == 0;
  const auto [m0, m1] = posterior_.HiddenRange(share);
  const auto [b0, b1] = share.Range(B);  // this member's clips of mu_x(t-1) and r_t
  const Buffer& scale = velocity_output_ ? step_std_ : decoder_std_;  // DvaeDecoder::StepScale
  // r_t = (s_t - mu_x(t-1)) / scale for clip b, s_t being time-major row t of the states.
  const auto residual_of_clip = [&](int64_t t, int64_t b) {
    for (int64_t d = 0; d < D; ++d) {
      w.residual[b * D + d] = (w.states[(t * B + b) * D + d] - w.chain_mean[b * D + d]) / scale[d];
    }
  };

  // h_0, c_0 = d_ini(x0) (row 0 of h_all); mu_x(0) = x0.
  decoder_initial_.Forward(w.x0_decoder.data(), B, w.lstm_init.data(), w.first.data(), w.second.data(), share);
  if (lead) {
    for (int64_t b = 0; b < B; ++b) {
      std::copy_n(&w.lstm_init[b * 2 * H], H, &w.h_all[b * H]);
      std::copy_n(&w.lstm_init[b * 2 * H + H], H, &w.c[b * H]);
    }
  }
  if (reads_residual_) {
    for (int64_t b = b0; b < b1; ++b) {
      std::copy_n(&w.x0[b * D], D, &w.chain_mean[b * D]);
      residual_of_clip(1, b);
    }
  }
  share.Sync();  // every member reads all of h_0, c's units and r_1
  for (int64_t t = 0; t < T; ++t) {
    const float* h_prev = &w.h_all[t * B * H];
    for (int64_t b = 0; b < B; ++b) {
      std::copy(&w.data_terms[(t * B + b) * M + m0], &w.data_terms[(t * B + b) * M + m1], &w.pre[b * M + m0]);
    }
    posterior_latent_part_.ApplyOutputs(h_prev, B, H, w.pre.data(), M, true, m0, m1);
    if (reads_residual_) posterior_residual_part_.ApplyOutputs(w.residual.data(), B, D, w.pre.data(), M, true, m0, m1);
    float* q = &w.posterior[t * B * 2 * Z];
    posterior_.FromFirstLayer(w.pre.data(), B, q, w.second.data(), share);
    decoder_lstm_.Step(h_prev, w.c.data(), w.gates.data(), B, &w.h_all[(t + 1) * B * H], w.c.data(), share, q, 2 * Z);
    if (reads_residual_ && t + 1 < T) {
      // mu_x(t+1) from h_{t+1} as DvaeDecoder::NextMean, then r for the next step.
      decoder_output_.Forward(&w.h_all[(t + 1) * B * H], B, w.step_out.data(), w.first.data(), w.second.data(),
                              share);
      for (int64_t b = b0; b < b1; ++b) {
        MeanRow(&w.step_out[b * D], &w.chain_mean[b * D], &w.x0[b * D]);
        std::copy_n(&w.step_out[b * D], D, &w.chain_mean[b * D]);
        residual_of_clip(t + 2, b);
      }
      share.Sync();  // the next step's first layer reads every clip's r
    }
  }
}

}  // namespace mdvae
