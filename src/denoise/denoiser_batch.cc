#include "denoise/denoiser_batch.h"

#include <algorithm>

#include "common/error.h"

namespace mdvae {

void CheckDenoiserBatch(const DenoiserBatch& batch, int64_t state_dim, int64_t observation_dim) {
  const auto& s = batch.states;
  if (!s.defined() || s.dim() != 3 || s.size(2) != state_dim || s.size(1) < 2) {
    throw MakeError("MotionDenoiser", "states must be [B,T+1,", state_dim, "] with T >= 1, got ",
                    s.defined() ? s.sizes() : c10::IntArrayRef{});
  }
  const std::vector<int64_t> obs_shape{s.size(0), s.size(1), observation_dim};
  if (!batch.y.defined() || !batch.mask.defined() || batch.y.sizes() != c10::IntArrayRef(obs_shape) ||
      batch.mask.sizes() != c10::IntArrayRef(obs_shape)) {
    throw MakeError("MotionDenoiser", "y and mask must be ", c10::IntArrayRef(obs_shape), ", got ",
                    batch.y.defined() ? batch.y.sizes() : c10::IntArrayRef{}, " and ",
                    batch.mask.defined() ? batch.mask.sizes() : c10::IntArrayRef{});
  }
}

DenoiserBatch ConcatBatches(const std::vector<DenoiserBatch>& batches) {
  std::vector<torch::Tensor> s, y, m, b;
  int64_t k = 1;
  for (const auto& x : batches) k = std::max<int64_t>(k, x.betas.size(1));
  for (const auto& x : batches) {
    s.push_back(x.states);
    y.push_back(x.y);
    m.push_back(x.mask);
    b.push_back(torch::constant_pad_nd(x.betas, {0, k - x.betas.size(1)}));
  }
  return {torch::cat(s), torch::cat(y), torch::cat(m), torch::cat(b)};
}

DenoiserBatch SelectBatch(const DenoiserBatch& batch, const torch::Tensor& index) {
  return {batch.states.index_select(0, index), batch.y.index_select(0, index),
          batch.mask.index_select(0, index), batch.betas.index_select(0, index)};
}

}  // namespace mdvae
