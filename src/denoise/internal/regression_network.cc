#include "denoise/internal/regression_network.h"

#include "prior/inference_weights.h"

namespace mdvae {
namespace {

// [B, steps, width] float32 tensor of its own from a batch-major buffer.
torch::Tensor TensorOf(const std::vector<float>& v, int64_t batch, int64_t steps, int64_t width) {
  return torch::from_blob(const_cast<float*>(v.data()), {batch, steps, width}, torch::kFloat32).clone();
}

// [B, steps, width] (any float dtype) -> contiguous float32 (a view when already so).
torch::Tensor Float32(const torch::Tensor& x) { return x.detach().to(torch::kFloat32).contiguous(); }

}  // namespace

std::shared_ptr<const RegressionNetwork> MakeRegressionNetwork(const MotionDenoiserImpl& model) {
  return std::make_shared<const RegressionNetwork>(
      NamedWeightsOf(model), RegressionNetworkConfigOf(model.dvae()->config(), model.config()));
}

DenoiserOutput RunRegressionNetwork(const RegressionNetwork& network, const DenoiserBatch& batch, int threads) {
  const RegressionNetworkConfig& c = network.config();
  CheckDenoiserBatch(batch, c.state_dim, c.observation_dim);
  const int64_t B = batch.states.size(0), L = batch.states.size(1), T = L - 1;
  const int64_t D = c.state_dim, Z = c.latent_dim, H = c.hidden, O = c.observation_dim;
  const torch::Tensor states = Float32(batch.states), y = Float32(batch.y), mask = Float32(batch.mask);
  const RegressionOutputs r =
      network.Forward(states.data_ptr<float>(), y.data_ptr<float>(), mask.data_ptr<float>(), B, L, threads);
  DenoiserOutput out;
  out.x0.mu = torch::from_blob(const_cast<float*>(r.x0.data()), {B, D}, torch::kFloat32).clone();
  out.x0.logvar = torch::from_blob(const_cast<float*>(r.x0_logvar.data()), {B, D}, torch::kFloat32).clone();
  out.x0_sample = out.x0.mu;
  out.z = TensorOf(r.z, B, T, Z);
  out.mu_q = out.z;
  out.logvar_q = TensorOf(r.logvar_q, B, T, Z);
  out.mu_x = TensorOf(r.mu_x, B, T, D);
  out.h = TensorOf(r.h, B, L, H);
  out.noise.alpha = TensorOf(r.alpha, B, L, O);
  out.noise.beta = TensorOf(r.beta, B, L, O);
  return out;
}

std::shared_ptr<const RegressionNetwork> RegressionNetworkCache::Get(const MotionDenoiserImpl& model) {
  std::vector<std::pair<const void*, int64_t>> now;
  for (const auto& t : model.parameters()) now.emplace_back(t.data_ptr(), t._version());
  for (const auto& t : model.buffers()) now.emplace_back(t.data_ptr(), t._version());
  std::lock_guard<std::mutex> lock(mutex_);
  if (!network_ || now != fingerprint_) {
    network_ = MakeRegressionNetwork(model);
    fingerprint_ = std::move(now);
  }
  return network_;
}

}  // namespace mdvae
