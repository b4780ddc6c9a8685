// Per-window estimates of any denoising mode (regression, optimize, finetune-clip) -> the
// clip's DenoiseResult: canonical windows back to the world, cross-faded with StitchWindows /
// StitchStateWindows (motion/windows.h), then resampled to the input's frame rate.
#pragma once

#include <torch/torch.h>

#include <string>

#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "denoise/denoise_result.h"
#include "denoise/temporal_fusion.h"
#include "motion/motion_sequence.h"

namespace mdvae {

// All [W,L,...] in each window's canonical frame, frames 0..T.
struct WindowEstimates {
  torch::Tensor states;    // [W,L,D] decoded states
  torch::Tensor decoded;   // [W,L,66] M_beta(states), cm
  torch::Tensor fused;     // [W,L,66] Eq. 11 estimate, cm (needed only when the fusion is per frame)
  torch::Tensor variance;  // [W,L,22] E[v] averaged over x, y, z, cm^2
};

// 30 Hz result of the clip from its windows' estimates (rows [first, first + W) of each
// tensor, W = windows.starts.size()). The fused joints: the windows' Eq. 11 estimates stitched
// when fusion.PerFrame(), else TemporalFusion of the stitched decoded joints and the clip's
// observation.
DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& windows,
                                    const WindowEstimates& estimates, const TemporalFusionOptions& fusion,
                                    int64_t first = 0);

// 30 Hz results -> fps with n frames (states blended linearly, rotations re-projected by
// UnpackState's Gram-Schmidt). The identity at 30 Hz with n frames.
DenoiseResult ToInputRate(const DenoiseResult& r30, double fps, int64_t n);

// A 30 Hz result of ClipFromObservation(obs) at the observation's rate and frame count, with its mask.
DenoiseResult FinishObservationResult(const DenoiseResult& r30, const Observation& obs, const std::string& where);
// A 30 Hz result of ClipFromSequence(seq) at the sequence's rate, hands and gender passed through.
DenoiseResult FinishSequenceResult(const DenoiseResult& r30, const MotionSequence& seq);

}  // namespace mdvae
