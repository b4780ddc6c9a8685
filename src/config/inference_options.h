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

// `base` with the command-line overrides of `mdvae denoise` and `mdvae-denoise` applied, each
// validated under its flag's name: a decoder variance of 0 and sigmas of -1 keep base's value.
InferenceOptions WithInferenceOverrides(InferenceOptions base, double decoder_variance_cm2,
                                        double canonical_sigma_frames, double fusion_observation_sigma_frames,
                                        double fusion_decoder_sigma_frames);

// The temporal fusion settings in metres (the unit of DenoiseResult's joints).
TemporalFusionOptions FusionOptionsOf(const InferenceOptions& options);

}  // namespace mdvae
