#include "prior/inference_weights.h"

#include "nn/inference_layers.h"
#include "prior/mlp.h"

namespace mdvae {

static_assert(kInferenceMlpGroups == kMlpGroupNormGroups, "the lean MLP must group like prior/mlp.h");

WeightArray WeightArrayOf(const torch::Tensor& t) {
  WeightArray a;
  if (!t.defined()) return a;
  const torch::Tensor c = t.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  a.shape.assign(c.sizes().begin(), c.sizes().end());
  a.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return a;
}

NamedWeights NamedWeightsOf(const torch::nn::Module& module) {
  NamedWeights out;
  for (const auto& p : module.named_parameters()) out.emplace(p.key(), WeightArrayOf(p.value()));
  for (const auto& b : module.named_buffers()) out.emplace(b.key(), WeightArrayOf(b.value()));
  return out;
}

}  // namespace mdvae
