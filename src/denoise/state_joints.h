// M_beta on DVAE states: the 22 body joints (cm) of the body model posed by a state's
// trans, root and body 6D blocks (hands at rest). Differentiable; the denoiser's data term
// compares observations with these, not with the state's joint slots, as the seed's
// M_beta(mu_x) does.
#pragma once

#include <torch/torch.h>

namespace mdvae {

class BodyModel;

// x [...,D] (D = 201), betas [B,K] matching x's first dimension, [K] or undefined (mean
// shape) -> [...,66] in x's dtype: joints 0..21 in centimetres, flattened (j, d).
torch::Tensor StateJointsCm(const BodyModel& body, const torch::Tensor& x, const torch::Tensor& betas);

}  // namespace mdvae
