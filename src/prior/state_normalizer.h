// Per-dimension standardisation of the DVAE state at the networks' inputs and
// outputs. The state is in centimetre-like units (kernels/state_units.h) so that
// sigma_x = 1 and the noise prior mean centimetres; raw values reach hundreds
// of units, which saturates LSTM gates and makes the output layer crawl towards
// them at Adamax's step size. So every network reads (x - mean) / std and the
// decoder head emits mu_x = mean + std * d_x(h): the likelihoods and losses stay
// in state units, only the networks see unit-scale numbers. mean and std are
// buffers (checkpoint keys "*.normalizer.mean", "*.normalizer.std"), computed
// once from the training windows; the default (0, 1) is the identity.
#pragma once

#include <torch/torch.h>

namespace mdvae {

class StateNormalizerImpl : public torch::nn::Module {
 public:
  explicit StateNormalizerImpl(int64_t state_dim);

  torch::Tensor Normalize(const torch::Tensor& x) const;     // [..., D]
  torch::Tensor Denormalize(const torch::Tensor& xn) const;  // [..., D]
  // Copies mean and std [D] into the buffers (no gradient); throws
  // mdvae::Error on a wrong size, a non-finite entry or std <= 0.
  void Set(const torch::Tensor& mean, const torch::Tensor& std);

  const torch::Tensor& mean() const { return mean_; }
  const torch::Tensor& std() const { return std_; }

 private:
  torch::Tensor mean_, std_;
};
TORCH_MODULE(StateNormalizer);

struct StateStatistics {
  torch::Tensor mean;  // [D]
  torch::Tensor std;   // [D], at least min_std
  // Of the frame-to-frame steps x_t - x_{t-1} within windows (the "velocity" decoder's
  // output scale); undefined where not computed (a model without that form ignores them).
  torch::Tensor step_mean;  // [D]
  torch::Tensor step_std;   // [D], at least min_step_std
};

// Mean and standard deviation per dimension over every frame of windows
// [W, T+1, D]; std is floored at min_std (state units) so that near-constant
// dimensions (canonical frame-0 translation) are not blown up. The same of the
// steps between consecutive frames of each window, floored at min_step_std (a
// step is ~1/30 of a second: centimetres, not tens of them).
StateStatistics ComputeStateStatistics(const torch::Tensor& windows, double min_std = 1.0,
                                       double min_step_std = 0.05);

}  // namespace mdvae
