#include "prior/motion_dvae.h"

#include "common/error.h"

namespace mdvae {

torch::Tensor ReparameterisedSample(const GaussianParams& p,
                                    c10::optional<at::Generator> generator) {
  auto eps = torch::randn(p.mu.sizes(), generator, p.mu.options());
  return p.mu + torch::exp(0.5 * p.logvar) * eps;
}

MotionDvaeImpl::MotionDvaeImpl(const DvaeConfig& config) : config_(config) {
  config_.Validate("config '" + config.name + "'");
  decoder_ = register_module("decoder", DvaeDecoder(DecoderOptionsOf(config_)));
  prior_ = register_module("prior", LatentPrior(LatentPriorOptionsOf(config_)));
  encoder_ = register_module("encoder", DvaeEncoder(EncoderOptionsOf(config_)));
}

void MotionDvaeImpl::SetStateStatistics(const StateStatistics& stats) {
  decoder_->normalizer()->Set(stats.mean, stats.std);
  encoder_->normalizer()->Set(stats.mean, stats.std);
  if (decoder_->step_normalizer()) {
    if (!stats.step_mean.defined() || !stats.step_std.defined()) {
      throw Error("MotionDvae", "the \"velocity\" decoder needs the statistics of the frame steps");
    }
    decoder_->step_normalizer()->Set(stats.step_mean, stats.step_std);
  }
}

void MotionDvaeImpl::CheckState(const torch::Tensor& x, int64_t dims, const char* what) const {
  if (!x.defined() || x.dim() != dims || x.size(-1) != config_.state_dim) {
    throw MakeError("MotionDvae", what, " must be ", dims, "-d with last dimension ",
                    config_.state_dim, ", got ", x.defined() ? x.sizes() : c10::IntArrayRef{});
  }
}

DvaeOutput MotionDvaeImpl::Forward(const torch::Tensor& window, bool sample,
                                   c10::optional<at::Generator> generator) {
  CheckState(window, 3, "window [B,T+1,D]");
  const int64_t T = window.size(1) - 1;
  if (T < 1) throw MakeError("MotionDvae", "window needs at least 2 frames, got ", T + 1);
  const auto x0 = window.select(1, 0);
  const auto x = window.slice(1, 1);

  const LstmState start = config_.posterior_from_decoder() ? decoder_->Initial(x0) : encoder_->Initial(x0);
  const LatentPath q = InferLatents(encoder_->DataStates(x), start, sample, generator, x0, x);
  DvaeOutput out;
  out.z = q.z;
  out.mu_q = q.mu;
  out.logvar_q = q.logvar;
  DecoderOutput dec = Decode(x0, out.z);
  out.mu_x = dec.mu_x;
  out.mu_p = dec.mu_p;
  out.logvar_p = dec.logvar_p;
  out.h = dec.h;
  return out;
}

LatentPath MotionDvaeImpl::InferLatents(const torch::Tensor& h_data, LstmState latent, bool sample,
                                        c10::optional<at::Generator> generator, const torch::Tensor& x0,
                                        const torch::Tensor& x) {
  // h^data's share of e_glob's first layer for every t in one product; the latent LSTM
  // depends on the z drawn, so the chain itself steps one frame at a time.
  const std::vector<torch::Tensor> data_terms = encoder_->PosteriorDataTerm(h_data).unbind(1);
  const size_t T = data_terms.size();
  const bool residual = config_.posterior_reads_residual();
  torch::Tensor mean, scale;  // mu_x(t-1) and the steps' scale, "residual" only
  if (residual) {
    if (!x0.defined() || !x.defined() || x.dim() != 3 || x.size(1) != static_cast<int64_t>(T)) {
      throw Error("MotionDvae", "a \"residual\" posterior needs x0 [B,D] and x_{1:T} [B,T,D]");
    }
    mean = x0;
    scale = decoder_->StepScale();
  }
  std::vector<torch::Tensor> zs, mus, logvars;
  for (size_t t = 0; t < T; ++t) {
    const auto r_t = residual ? (x.select(1, static_cast<int64_t>(t)) - mean) / scale : torch::Tensor();
    GaussianParams q = encoder_->PosteriorStep(latent.h, data_terms[t], r_t);
    auto z_t = sample ? ReparameterisedSample(q, generator) : q.mu;
    if (t + 1 < T) {  // h^lat_T is never used
      latent = config_.posterior_from_decoder() ? decoder_->Step(z_t, latent) : encoder_->Step(z_t, latent);
      if (residual) mean = decoder_->NextMean(latent.h, mean, x0);
    }
    zs.push_back(z_t);
    mus.push_back(q.mu);
    logvars.push_back(q.logvar);
  }
  return {torch::stack(zs, 1), torch::stack(mus, 1), torch::stack(logvars, 1)};
}

DecoderOutput MotionDvaeImpl::Decode(const torch::Tensor& x0, const torch::Tensor& z) {
  CheckState(x0, 2, "x0 [B,D]");
  if (z.dim() != 3 || z.size(0) != x0.size(0) || z.size(2) != config_.latent_dim) {
    throw MakeError("MotionDvae", "z must be [", x0.size(0), ",T,", config_.latent_dim, "], got ",
                    z.sizes());
  }
  const int64_t T = z.size(1);
  const LstmState s = decoder_->Initial(x0);
  const auto h_all = torch::cat({s.h.unsqueeze(1), decoder_->Unroll(z, s)}, 1);  // h_0 .. h_T [B,T+1,H]
  DecoderOutput out;
  out.h = h_all.slice(1, 1);
  out.mu_x = decoder_->Mean(out.h, x0);
  GaussianParams p = prior_(h_all.slice(1, 0, T));  // prior of z_t from h_{t-1}
  out.mu_p = p.mu;
  out.logvar_p = p.logvar;
  return out;
}

PriorRollout MotionDvaeImpl::SamplePrior(const torch::Tensor& x0, int64_t T,
                                         c10::optional<at::Generator> generator) {
  CheckState(x0, 2, "x0 [B,D]");
  if (T < 1) throw MakeError("MotionDvae", "SamplePrior needs T >= 1, got ", T);
  LstmState s = decoder_->Initial(x0);
  std::vector<torch::Tensor> zs, hs, mus, logvars;
  for (int64_t t = 0; t < T; ++t) {
    GaussianParams p = prior_(s.h);
    auto z_t = ReparameterisedSample(p, generator);
    s = decoder_->Step(z_t, s);
    zs.push_back(z_t);
    hs.push_back(s.h);
    mus.push_back(p.mu);
    logvars.push_back(p.logvar);
  }
  PriorRollout out;
  out.z = torch::stack(zs, 1);
  out.decoded.h = torch::stack(hs, 1);
  out.decoded.mu_x = decoder_->Mean(out.decoded.h, x0);
  out.decoded.mu_p = torch::stack(mus, 1);
  out.decoded.logvar_p = torch::stack(logvars, 1);
  return out;
}

}  // namespace mdvae
