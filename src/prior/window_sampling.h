// The order in which an epoch visits the training windows, and the source balance that can
// weight it. A corpus assembled from several studios and rigs is dominated by its largest
// source: with the shipped corpus, two Bandai folders give 72 % of the training windows and
// the prior reconstructs the smaller folders (Bandai dataset-1, the CMU takes) two to three and
// a half times worse than those, on training takes as on held-out ones (docs/prior.md, "By
// source folder").
// Drawing each window with a probability that falls with the size of its source folder gives
// the small sources more of the steps without changing the windows themselves.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

// Throws "--train_source_balance: must be in [0, 1], got B" unless 0 <= balance <= 1.
void CheckSourceBalance(double balance);

// Sampling weights of windows from their source folders (one label per window): a window of
// a folder holding n windows weighs n^(-balance), scaled so that the weights average 1 (the
// expected draws of the window per epoch). balance 0: all 1; balance 1: every folder gets
// the same share of the draws. Throws as CheckSourceBalance does.
std::vector<double> SourceBalanceWeights(const std::vector<std::string>& window_folders, double balance);

// The windows of epoch `epoch`: without weights, a permutation of 0..W-1 (each window once);
// with weights (one per window, >= 0, not all 0), W draws with replacement, window i drawn
// with probability weights[i] / sum. Both come from a generator seeded by seed + epoch, so a
// resumed run draws the same order.
torch::Tensor EpochWindowOrder(int64_t num_windows, const std::vector<double>& weights, int64_t seed,
                               int64_t epoch);

}  // namespace mdvae
