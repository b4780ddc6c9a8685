// The windows the denoiser reads in one pass, each canonical from its noisy first frame.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

namespace mdvae {

struct DenoiserBatch {
  torch::Tensor states;  // [B,L,D] observation states s_{0:T} (L = T+1)
  torch::Tensor y;       // [B,L,66] observed joints, cm (missing entries already filled)
  torch::Tensor mask;    // [B,L,66] 1 observed / 0 missing (float)
  torch::Tensor betas;   // [B,K] or undefined (mean shape)
};

// Throws "MotionDenoiser: ..." unless states are [B,T+1,state_dim] with T >= 1 and y and mask
// [B,T+1,observation_dim].
void CheckDenoiserBatch(const DenoiserBatch& batch, int64_t state_dim, int64_t observation_dim);

// Concatenates the batches of several clips along dimension 0 (same L; betas zero-padded to
// the longest K).
DenoiserBatch ConcatBatches(const std::vector<DenoiserBatch>& batches);
// The windows `index` (int64 [W']) of `batch`.
DenoiserBatch SelectBatch(const DenoiserBatch& batch, const torch::Tensor& index);

}  // namespace mdvae
