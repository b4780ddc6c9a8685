// Motion of any length drawn from the prior (Eq. 1 rolled out with z_t ~ d_z(h_{t-1})),
// starting at a given first frame: what `mdvae sample` writes.
//
// The prior is trained on windows of T frames, so a longer draw is a chain of windows, each
// started (d_ini) from the last frame drawn so far, canonicalised from that frame (the way
// every training window is). Nothing in the model knows where the floor is, and a draw's
// height drifts over a chain of windows (docs/prior.md "Sampling from the prior"). With
// `candidates` > 1 each window is drawn that many times from the same start and the draw
// whose lowest foot joint stays closest to the floor is kept: a best-of-K draw from the
// prior conditioned on staying on the ground, which changes no weight. The floor is the
// lowest foot joint of the first frame.
#pragma once

#include <ATen/core/Generator.h>
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "prior/motion_dvae.h"

namespace mdvae {

struct PriorMotionSamplerOptions {
  int64_t frames = 90;     // frames to return, the first frame included (>= 2)
  int64_t candidates = 1;  // draws per window (>= 1); 1: the plain prior draw
};

struct PriorMotionSamplerSummary {
  int64_t windows = 0;  // windows drawn
  // Per window: FloorDistance of the kept draw, and the mean of FloorDistance over all
  // `candidates` draws of that window (what a single draw gives on average), metres.
  std::vector<double> kept_floor_distance_m;
  std::vector<double> mean_floor_distance_m;
};

// Mean over frames of |lowest foot joint z - floor_z| (metres) of joints [F,22,3] (z up):
// how far a draw's lowest foot is from the floor, above or below it. Two-sided, so that the
// choice does not trade sinking for floating.
double FloorDistance(const torch::Tensor& joints, double floor_z);

// Index of the candidate with the least FloorDistance among joints [K,F,22,3] (the first on
// ties). Throws mdvae::Error on shapes.
int64_t ClosestToFloor(const torch::Tensor& joints, double floor_z);

// States [frames, D] in the frame of x0 (world): row 0 is x0 [1,D] itself, then the drawn
// frames. Draws use `generator` (one batched draw of `candidates` rows per window). Throws
// mdvae::Error on bad options or x0.
torch::Tensor SampleMotionFromPrior(MotionDvae& model, const torch::Tensor& x0,
                                    const PriorMotionSamplerOptions& options, at::Generator generator,
                                    PriorMotionSamplerSummary* summary = nullptr);

}  // namespace mdvae
