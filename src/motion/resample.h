// Resampling a MotionSequence to another frame rate (evaluations and training use 30 Hz).
#pragma once

#include "motion/motion_sequence.h"

namespace mdvae {

// The rate HuMoR / Motion-DVAE train and evaluate at.
constexpr double kDefaultTargetFps = 30.0;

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
