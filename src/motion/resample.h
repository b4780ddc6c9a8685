// Resampling a MotionSequence to another frame rate (evaluations and training use 30 Hz).
#pragma once

#include "motion/motion_sequence.h"

namespace mdvae {

// The rate HuMoR / Motion-DVAE train and evaluate at.
constexpr double kDefaultTargetFps = 30.0;

// The sampling grid of every resampler here: output frame k sits at time k / dst_fps, i.e. at
// input coordinate s_k = k * src_fps / dst_fps, snapped to the nearest integer when within 1e-9
// (so that every 4th frame of 120 -> 30 Hz is an input frame exactly) and clamped to the last
// input frame N-1. n_out < 0: the frames k whose s_k <= N-1 (+1e-9), the output spanning the
// input's time; n_out >= 0: exactly n_out frames, those past the input's end holding its last.

// Linear interpolation along dimension 0 of values [N, ...] (any floating dtype, the weights
// in that dtype) onto the grid above: frames floor(s_k) and floor(s_k)+1 blended, exact copies
// of input frames where s_k is an integer. Returns `values` itself when the grid is the
// identity (same rate, n_out N or < 0).
torch::Tensor ResampleLinear(const torch::Tensor& values, double src_fps, double dst_fps,
                             int64_t n_out = -1);

// Output frame k sits at time k / target_fps, for every k whose time is <= the last input
// frame's time (N-1)/fps. Its input coordinate s = k * fps / target_fps; when s is an
// integer (to 1e-9, e.g. every 4th frame for 120 -> 30) the input frame is copied exactly,
// otherwise frames floor(s) and floor(s)+1 are blended with a = s - floor(s): every joint
// rotation (root, body and hands) by shortest-path quaternion slerp, trans linearly.
// betas and gender are copied; fps becomes target_fps.
// Throws mdvae::Error("target_fps: ...") for a non-positive rate, and the ValidateSequence
// errors ("sequence: ...") for an invalid input.
MotionSequence ResampleSequence(const MotionSequence& seq, double target_fps);

}  // namespace mdvae
