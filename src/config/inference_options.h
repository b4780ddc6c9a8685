// The settings denoising reads that fine-tuning did not depend on: how much the decoder is
// trusted against the observation, how each window's canonical frame is found, and the
// temporal fusion's widths. MODEL_DIR/denoiser.json holds the values a model was tuned with;
// Denoise takes them with each call (DenoiseOptions::inference), so the model itself never
// changes during inference.
#pragma once

#include <string>

#include "config/denoiser_config.h"
#include "kernels/temporal_fusion.h"

namespace mdvae {

// The frame rate of the clips the denoiser sees (motion/resample.h's kDefaultTargetFps; this
// module links no LibTorch, so denoise/denoise.cc checks the two agree).
constexpr double kInferenceFramesPerSecond = 30.0;

struct InferenceOptions {
  // sigma_x^2 of Eq. 11 (cm^2 per coordinate): how far M_beta(mu_x) is from clean motion.
  double decoder_variance_cm2 = 1.0;
  // Gaussian sigma (frames at 30 Hz) of the joint smoothing whose IK sets each window's
  // canonical frame; 0: the raw observation.
  double canonical_sigma_frames = 0.0;
  // The final estimate (denoise/temporal_fusion.h): Eq. 11 over a Gaussian kernel of
  // fusion_observation_sigma_frames frames, against the decoded motion smoothed by
  // fusion_decoder_sigma_frames. Both 0: Eq. 11 frame by frame.
  double fusion_observation_sigma_frames = 0.0;
  double fusion_decoder_sigma_frames = 0.0;
  // Joint speed (m/s at 30 Hz) at which that smoothing is half undone, towards the raw decoded
  // motion where a joint moves fast (TemporalFusionOptions::decoder_sharp_speed); 0: off.
  double fusion_decoder_sharp_speed_m_s = 0.0;
  // What those fast joints get: the decoded motion smoothed by this many frames (at 30 Hz;
  // TemporalFusionOptions::decoder_sharp_sigma_frames); 0: the raw decoded motion.
  double fusion_decoder_sharp_sigma_frames = 0.0;
  // Fit a line rather than a constant to the residuals near each frame (TemporalFusionOptions::
  // local_linear). Not part of denoiser.json; off by default everywhere, the streaming
  // denoiser's newest frames included (StreamingDenoiserOptions::local_linear_fusion).
  bool fusion_local_linear = false;

  // Throws "<where>: <field> must be ..." (the messages of DenoiserConfig::Validate).
  void Validate(const std::string& where) const;
};

// The inference settings a denoiser config holds.
InferenceOptions InferenceOptionsOf(const DenoiserConfig& config);
// Those settings written into `config` (what LoadDenoiserFolder takes from denoiser.json).
void SetInferenceOptions(const InferenceOptions& options, DenoiserConfig* config);

// The command-line overrides of `mdvae denoise`, `mdvae stream` and `mdvae-denoise`, one per flag
// of the same name: a decoder variance of 0 and the other fields' -1 keep the model's value.
struct InferenceOverrides {
  double decoder_variance_cm2 = 0.0;
  double canonical_sigma_frames = -1.0;
  double fusion_observation_sigma_frames = -1.0;
  double fusion_decoder_sigma_frames = -1.0;
  double fusion_decoder_sharp_speed_m_s = -1.0;
  double fusion_decoder_sharp_sigma_frames = -1.0;
};

// `base` with the overrides applied, each validated under its flag's name.
InferenceOptions WithInferenceOverrides(InferenceOptions base, const InferenceOverrides& overrides);

// The temporal fusion settings in metres (the unit of DenoiseResult's joints).
TemporalFusionOptions FusionOptionsOf(const InferenceOptions& options);

}  // namespace mdvae
