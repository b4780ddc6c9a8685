// The flags that set a denoiser's inference settings (config/inference_options.h), defined once
// for `mdvae` (finetune stores them; denoise and stream override the model's denoiser.json) and
// `mdvae-denoise` (which compiles this file too, so it needs only gflags and config/).
#pragma once

#include <gflags/gflags.h>

#include "config/inference_options.h"

DECLARE_double(decoder_variance_cm2);             // sigma_x^2 of Eq. 11
DECLARE_double(canonical_sigma_frames);           // canonical-frame smoothing
DECLARE_double(fusion_observation_sigma_frames);  // temporal fusion widths
DECLARE_double(fusion_decoder_sigma_frames);
DECLARE_double(fusion_decoder_sharp_speed_m_s);
DECLARE_double(fusion_decoder_sharp_sigma_frames);

namespace mdvae::app {
// The flags above as overrides of a model's denoiser.json (denoise, stream, mdvae-denoise).
InferenceOverrides InferenceOverridesFromFlags();
}  // namespace mdvae::app
