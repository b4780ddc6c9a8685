// The machinery every filter of filters/ shares: the input checks, and the loop that runs a
// one-dimensional filter over each joint-coordinate trajectory ("track") of joints [N,J,3].
#pragma once

#include <torch/torch.h>

#include <functional>
#include <string>
#include <vector>

namespace mdvae::internal {

// One trajectory: values[t] and whether frame t was observed (an unobserved value is NaN or
// stale: a filter must not read it). out has the same length; the filter writes every frame.
using TrackFilter =
    std::function<void(const std::vector<double>& values, const std::vector<bool>& observed, std::vector<double>* out)>;

// Checks joints [N,J,3] (N >= 1) and observed [N,J] (undefined: every finite entry), naming
// `who` in the error; an entry is observed where the mask is set and all 3 coordinates are finite.
// Returns the [N,J] bool mask so derived.
torch::Tensor CheckedObservedMask(const torch::Tensor& joints, const torch::Tensor& observed, const std::string& who);

// Runs `filter` on every track of joints [N,J,3] float64 with mask [N,J] (CheckedObservedMask's).
// A joint observed in no frame stays NaN (the filter is not called for it). Returns [N,J,3] float64.
torch::Tensor FilterTracks(const torch::Tensor& joints, const torch::Tensor& mask, const TrackFilter& filter);

// The gap-filled form the non-causal filters (Savitzky-Golay, Butterworth) start from:
// motion/gap_fill.h's linear fill, then `filter` on each track with every frame observed.
torch::Tensor FilterFilledTracks(const torch::Tensor& joints, const torch::Tensor& mask,
                                 const std::function<std::vector<double>(const std::vector<double>&)>& filter);

}  // namespace mdvae::internal
