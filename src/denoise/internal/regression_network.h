// The lean regression network (nn/regression_network.h, LibTorch-free) of a MotionDenoiser:
// built from the model's weights, run on a DenoiserBatch, its outputs as DenoiserOutput
// tensors. MotionDenoiserImpl::ForwardRegression is this with the model's cached network.
#pragma once

#include <torch/torch.h>

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "denoise/motion_denoiser.h"
#include "nn/regression_network.h"

namespace mdvae {

// A copy of the weights of `model` (its parameters and buffers by checkpoint name).
std::shared_ptr<const RegressionNetwork> MakeRegressionNetwork(const MotionDenoiserImpl& model);

// batch as MotionDenoiser::Forward; returns its fields with sample = false except mu_p,
// logvar_p (undefined) and x0_sample (= x0.mu). Throws mdvae::Error on wrong shapes.
// threads: RegressionNetwork::Forward's.
DenoiserOutput RunRegressionNetwork(const RegressionNetwork& network, const DenoiserBatch& batch, int threads = 1);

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
