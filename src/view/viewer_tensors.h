// Viewer sequences from LibTorch tensors: for a caller that holds its motions in memory (a
// study report's methods) rather than in files (view/clip_from_files.h).
#pragma once

#include <torch/torch.h>

#include <string>

#include "view/viewer_page.h"

namespace mdvae {

// joints: [N,22,3] metres world, any floating dtype (NaN = not seen); noise_variance: [N,22] m^2,
// or undefined. Copied to float32. Throws mdvae::Error("<label>: joints have shape [..],
// expected [N,22,3]") (or the same for noise_variance, "[N,22]").
ViewerSequence MakeViewerSequence(const std::string& label, const torch::Tensor& joints,
                                  const torch::Tensor& noise_variance = torch::Tensor(), const std::string& color = "");

}  // namespace mdvae
