#include "inference_flags.h"

DEFINE_double(decoder_variance_cm2, 0.0,
              "finetune: sigma_x^2 of Eq. 11 to store in the denoiser (cm^2 per coordinate; 0: 1, the "
              "seed's; `mdvae reconstruct` measures it); denoise: override the model's (0: keep)");

DEFINE_double(canonical_sigma_frames, -1.0,
              "finetune: Gaussian sigma (frames) of the joint smoothing whose IK sets each window's canonical "
              "frame, stored in the denoiser (-1: 3; 0: the raw observation); denoise: override the model's "
              "(-1: keep)");

DEFINE_double(fusion_observation_sigma_frames, -1.0,
              "Temporal fusion (docs/denoising.md): Gaussian sigma (frames at 30 Hz) over which Eq. 11 pools "
              "the observation's residuals; 0 with --fusion_decoder_sigma_frames 0: Eq. 11 frame by frame. "
              "finetune stores it (-1: 3); denoise overrides the model's (-1: keep)");
DEFINE_double(fusion_decoder_sigma_frames, -1.0,
              "Temporal fusion: Gaussian sigma (frames at 30 Hz) of the decoded motion's smoothing before "
              "fusion. finetune stores it (-1: 3); denoise overrides the model's (-1: keep)");
DEFINE_double(fusion_decoder_sharp_speed_m_s, -1.0,
              "Temporal fusion: joint speed (m/s) at which the decoded motion's smoothing is half undone, "
              "so that fast limbs keep the decoder's acceleration (0: smooth everywhere). finetune stores "
              "it (-1: 0); denoise overrides the model's (-1: keep)");
DEFINE_double(fusion_decoder_sharp_sigma_frames, -1.0,
              "Temporal fusion: Gaussian sigma (frames at 30 Hz) of the decoded motion those fast limbs get "
              "(0: the raw decoded motion). finetune stores it (-1: 0); denoise overrides the model's (-1: keep)");

namespace mdvae::app {

InferenceOverrides InferenceOverridesFromFlags() {
  InferenceOverrides o;
  o.decoder_variance_cm2 = FLAGS_decoder_variance_cm2;
  o.canonical_sigma_frames = FLAGS_canonical_sigma_frames;
  o.fusion_observation_sigma_frames = FLAGS_fusion_observation_sigma_frames;
  o.fusion_decoder_sigma_frames = FLAGS_fusion_decoder_sigma_frames;
  o.fusion_decoder_sharp_speed_m_s = FLAGS_fusion_decoder_sharp_speed_m_s;
  o.fusion_decoder_sharp_sigma_frames = FLAGS_fusion_decoder_sharp_sigma_frames;
  return o;
}

}  // namespace mdvae::app
