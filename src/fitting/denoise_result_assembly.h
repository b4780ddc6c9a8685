// Per-window estimates of any denoising mode -> the clip's DenoiseResult, exactly as
// regression mode assembles them (denoise/regression_denoise.cc, whose helpers are private
// there): canonical windows back to the world, cross-faded with StitchWindows /
// StitchStateWindows, then resampled to the input's frame rate.
#pragma once

#include <torch/torch.h>

#include <string>

#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "denoise/regression_denoise.h"
#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

// All [W,L,...] in each window's canonical frame, frames 0..T.
struct WindowEstimates {
  torch::Tensor states;    // [W,L,D] decoded states
  torch::Tensor decoded;   // [W,L,66] M_beta(states), cm
  torch::Tensor fused;     // [W,L,66] Eq. 11 estimate, cm
  torch::Tensor variance;  // [W,L,66] E[v], cm^2
};

// 30 Hz result of the clip (as DenoiseClip returns).
DenoiseResult AssembleDenoiseResult(const ObservationClip& clip, const ClipWindows& windows,
                                    const WindowEstimates& estimates);

// A 30 Hz result of ClipFromObservation(obs) at the observation's rate and frame count, with its mask.
DenoiseResult FinishObservationResult(const DenoiseResult& r, const Observation& obs, const std::string& where);
// A 30 Hz result of ClipFromSequence(seq) at the sequence's rate, hands and gender passed through.
DenoiseResult FinishSequenceResult(const DenoiseResult& r, const MotionSequence& seq);

}  // namespace mdvae
