#include "config/inference_options.h"

#include <cmath>

#include "common/error.h"
#include "kernels/state_units.h"

namespace mdvae {

void InferenceOptions::Validate(const std::string& where) const {
  if (!(decoder_variance_cm2 > 0) || !std::isfinite(decoder_variance_cm2)) {
    throw MakeError(where, "decoder_variance_cm2 must be > 0, got ", decoder_variance_cm2);
  }
  if (!(canonical_sigma_frames >= 0) || !std::isfinite(canonical_sigma_frames)) {
    throw MakeError(where, "canonical_sigma_frames must be >= 0, got ", canonical_sigma_frames);
  }
  for (double w : {fusion_observation_sigma_frames, fusion_decoder_sigma_frames, fusion_decoder_sharp_sigma_frames}) {
    if (!(w >= 0) || !std::isfinite(w)) throw MakeError(where, "fusion kernel widths must be >= 0, got ", w);
  }
  if (!(fusion_decoder_sharp_speed_m_s >= 0) || !std::isfinite(fusion_decoder_sharp_speed_m_s)) {
    throw MakeError(where, "fusion_decoder_sharp_speed_m_s must be >= 0, got ", fusion_decoder_sharp_speed_m_s);
  }
}

InferenceOptions InferenceOptionsOf(const DenoiserConfig& config) {
  InferenceOptions o;
  o.decoder_variance_cm2 = config.decoder_variance_cm2;
  o.canonical_sigma_frames = config.canonical_sigma_frames;
  o.fusion_observation_sigma_frames = config.fusion_observation_sigma_frames;
  o.fusion_decoder_sigma_frames = config.fusion_decoder_sigma_frames;
  o.fusion_decoder_sharp_speed_m_s = config.fusion_decoder_sharp_speed_m_s;
  o.fusion_decoder_sharp_sigma_frames = config.fusion_decoder_sharp_sigma_frames;
  return o;
}

void SetInferenceOptions(const InferenceOptions& options, DenoiserConfig* config) {
  config->decoder_variance_cm2 = options.decoder_variance_cm2;
  config->canonical_sigma_frames = options.canonical_sigma_frames;
  config->fusion_observation_sigma_frames = options.fusion_observation_sigma_frames;
  config->fusion_decoder_sigma_frames = options.fusion_decoder_sigma_frames;
  config->fusion_decoder_sharp_speed_m_s = options.fusion_decoder_sharp_speed_m_s;
  config->fusion_decoder_sharp_sigma_frames = options.fusion_decoder_sharp_sigma_frames;
}

TemporalFusionOptions FusionOptionsOf(const InferenceOptions& options) {
  TemporalFusionOptions o;
  o.observation_sigma_frames = options.fusion_observation_sigma_frames;
  o.decoder_sigma_frames = options.fusion_decoder_sigma_frames;
  o.decoder_sharp_speed = options.fusion_decoder_sharp_speed_m_s / kInferenceFramesPerSecond;  // metres per frame
  o.decoder_sharp_sigma_frames = options.fusion_decoder_sharp_sigma_frames;
  o.local_linear = options.fusion_local_linear;
  o.decoder_variance = options.decoder_variance_cm2 / (kStateUnitsPerMetre * kStateUnitsPerMetre);
  return o;
}

InferenceOptions WithInferenceOverrides(InferenceOptions base, const InferenceOverrides& overrides) {
  auto set = [&base](double InferenceOptions::*field, double value, double keep, const char* flag) {
    if (value == keep) return;
    base.*field = value;
    base.Validate(flag);
  };
  set(&InferenceOptions::decoder_variance_cm2, overrides.decoder_variance_cm2, 0.0, "--decoder_variance_cm2");
  set(&InferenceOptions::canonical_sigma_frames, overrides.canonical_sigma_frames, -1.0, "--canonical_sigma_frames");
  set(&InferenceOptions::fusion_observation_sigma_frames, overrides.fusion_observation_sigma_frames, -1.0,
      "--fusion_observation_sigma_frames");
  set(&InferenceOptions::fusion_decoder_sigma_frames, overrides.fusion_decoder_sigma_frames, -1.0,
      "--fusion_decoder_sigma_frames");
  set(&InferenceOptions::fusion_decoder_sharp_speed_m_s, overrides.fusion_decoder_sharp_speed_m_s, -1.0,
      "--fusion_decoder_sharp_speed_m_s");
  set(&InferenceOptions::fusion_decoder_sharp_sigma_frames, overrides.fusion_decoder_sharp_sigma_frames, -1.0,
      "--fusion_decoder_sharp_sigma_frames");
  return base;
}

}  // namespace mdvae
