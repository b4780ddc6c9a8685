// The SMPL regulariser of Motion-DVAE training (the loss's M_beta term, prior/dvae_loss.h):
// the body the trainer, the training benchmark and `mdvae train` pose states with.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "prior/dvae_loss.h"
#include "smpl/body_model_data.h"

namespace mdvae {

// The SMPL regulariser's M_beta on states [N,D] (mean shape, since windows carry no
// betas; the same body is applied to prediction and target): joints 0..21 and, with
// vertex_stride > 0, every vertex_stride-th mesh vertex, in centimetres (state units).
// The vertices come from a reduced copy of the model (the chosen vertices plus one
// vertex on each joint whose regressor is one-hot), which poses those vertices exactly
// as the full model does at a fraction of its cost. vertex_stride 0: joints only.
// Cost (bench/train_bench, cpu config, batch 64): joints only adds little to a step;
// joints + every 10th vertex of the open body made a step ~20x slower, so `mdvae train`
// defaults to joints only (--train_vertex_stride 0) and the vertices are opt-in.
StateToBody MakeBodyRegulariser(const BodyModelData& body, int64_t vertex_stride,
                                torch::Dtype dtype = torch::kFloat32);

}  // namespace mdvae
