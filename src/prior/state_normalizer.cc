#include "prior/state_normalizer.h"

#include "common/error.h"

namespace mdvae {

StateNormalizerImpl::StateNormalizerImpl(int64_t state_dim) {
  mean_ = register_buffer("mean", torch::zeros({state_dim}));
  std_ = register_buffer("std", torch::ones({state_dim}));
}

torch::Tensor StateNormalizerImpl::Normalize(const torch::Tensor& x) const {
  return (x - mean_) / std_;
}

torch::Tensor StateNormalizerImpl::Denormalize(const torch::Tensor& xn) const {
  return xn * std_ + mean_;
}

void StateNormalizerImpl::Set(const torch::Tensor& mean, const torch::Tensor& std) {
  const int64_t D = mean_.size(0);
  if (!mean.defined() || !std.defined() || mean.numel() != D || std.numel() != D) {
    throw MakeError("StateNormalizer", "mean and std must have ", D, " entries, got ",
                    mean.defined() ? mean.numel() : 0, " and ", std.defined() ? std.numel() : 0);
  }
  if (!torch::isfinite(mean).all().item<bool>() || !torch::isfinite(std).all().item<bool>() ||
      !(std > 0).all().item<bool>()) {
    throw Error("StateNormalizer", "mean and std must be finite with std > 0");
  }
  torch::NoGradGuard no_grad;
  mean_.copy_(mean.reshape({D}).to(mean_.dtype()));
  std_.copy_(std.reshape({D}).to(std_.dtype()));
}

StateStatistics ComputeStateStatistics(const torch::Tensor& windows, double min_std,
                                       double min_step_std) {
  if (!windows.defined() || windows.dim() != 3 || windows.size(0) * windows.size(1) < 2) {
    throw MakeError("ComputeStateStatistics", "windows must be [W,T+1,D] with at least 2 frames, got ",
                    windows.defined() ? windows.sizes() : c10::IntArrayRef{});
  }
  const auto frames = windows.reshape({-1, windows.size(2)}).to(torch::kFloat64);
  StateStatistics s;
  s.mean = frames.mean(0).to(windows.dtype());
  s.std = frames.std(0, /*unbiased=*/false).clamp_min(min_std).to(windows.dtype());
  if (windows.size(1) >= 2) {
    const auto w64 = windows.to(torch::kFloat64);
    const auto steps = (w64.slice(1, 1) - w64.slice(1, 0, -1)).reshape({-1, windows.size(2)});
    s.step_mean = steps.mean(0).to(windows.dtype());
    s.step_std = steps.std(0, /*unbiased=*/false).clamp_min(min_step_std).to(windows.dtype());
  }
  return s;
}

}  // namespace mdvae
