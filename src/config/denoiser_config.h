// Settings of the unsupervised denoiser (seed Sec. 2-5), saved as MODEL_DIR/denoiser.json.
#pragma once

#include <string>

namespace mdvae {

// What `mdvae finetune` stores as canonical_sigma_frames by default (frames at 30 Hz).
constexpr double kFinetuneCanonicalSigmaFrames = 3.0;
// What `mdvae finetune` stores as the temporal fusion's kernel widths (frames at 30 Hz; tuned on
// the shared corpus's validation split, docs/denoising.md "Inference settings").
constexpr double kFinetuneFusionObservationSigmaFrames = 3.0;
constexpr double kFinetuneFusionDecoderSigmaFrames = 3.0;

struct DenoiserConfig {
  // "joints3d": y_t = the 22 body joints (cm, canonical), states from per-frame IK;
  // "smpl": AMASS-format parameters, states via StateFromSequence (y_t = their FK joints).
  std::string observation = "joints3d";
  int observation_dim = 66;  // 22 joints x 3
  int predictor_hidden = 0;  // LSTM / MLP width of the two predictors; 0 = the prior's lstm_hidden
  // Noise prior IG(lambda/2, lambda/2 * s^2) per coordinate, s = noise_prior_scale_cm. As a
  // scale mixture, y - M(x) is then Student-t with lambda degrees of freedom and scale s.
  // lambda = 4, s = 3 cm: prior mean E[v] = lambda s^2 / (lambda - 2) = 18 cm^2 (4.2 cm, the
  // size of pose-estimator and the 4 cm protocol's noise) with tails heavy enough for outliers.
  // The seed's IG(1, 1) (lambda = 2, s = 1 in these units) has no mean: a denoiser fine-tuned
  // with it let q_gamma explain 16 cm of decoder misfit as noise (docs/denoising.md, "Pipeline",
  // step 6 "Noise prior").
  double noise_prior_lambda = 4.0;
  double noise_prior_scale_cm = 3.0;
  // sigma_x^2 of Eq. 11 (cm^2 per coordinate): how far M_beta(mu_x) is from clean motion. The
  // seed's 1 cm^2 trusts the decoder far more than a small prior earns; `mdvae reconstruct`
  // measures the prior's own per-coordinate error on clean held-out windows.
  double decoder_variance_cm2 = 1.0;
  // Each window's canonical frame (heading and horizontal origin, from its first frame) is
  // taken from the IK of the observed joints smoothed by a Gaussian of this many frames:
  // one noisy frame's heading is ~30 degrees off under 4 cm joint noise, while the prior
  // only saw heading 0 at x_0. 0: the raw observation (also denoiser.json files written before
  // the key existed).
  // Fine-tuning stores it (kFinetuneCanonicalSigmaFrames unless told); denoising uses the same.
  double canonical_sigma_frames = 0.0;
  // The final estimate (denoise/temporal_fusion.h): Eq. 11 over a Gaussian kernel of
  // fusion_observation_sigma_frames frames, against the decoded motion smoothed by
  // fusion_decoder_sigma_frames. Both 0: Eq. 11 frame by frame (also denoiser.json files written
  // before these keys existed).
  double fusion_observation_sigma_frames = 0.0;
  double fusion_decoder_sigma_frames = 0.0;
  // Joint speed (m/s) at which the decoded motion's smoothing is half undone (InferenceOptions::
  // fusion_decoder_sharp_speed_m_s); 0: off (also denoiser.json files written before the key).
  double fusion_decoder_sharp_speed_m_s = 0.0;
  // Frames of smoothing those fast joints keep (InferenceOptions::fusion_decoder_sharp_sigma_frames);
  // 0: the raw decoded motion (also denoiser.json files written before the key).
  double fusion_decoder_sharp_sigma_frames = 0.0;
  bool full_elbo = true;     // keep +0.5 E[log v] in the data term (the seed drops it)
  double alpha_floor = 1e-3; // alpha = 1 + floor + softplus(.), beta = floor + softplus(.)
  int window = 30;           // T (frames after x0)
  int stride = 10;           // fine-tuning window stride
  std::string prior_config;  // the MotionDvae's DvaeConfig JSON (informational)

  void Validate(const std::string& where) const;
};

std::string DenoiserConfigToJson(const DenoiserConfig& config);
// Unknown keys or wrong types throw mdvae::Error("<where>: ...").
DenoiserConfig DenoiserConfigFromJson(const std::string& text, const std::string& where);

}  // namespace mdvae
