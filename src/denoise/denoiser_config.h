// Settings of the unsupervised denoiser (seed Sec. 2-5), saved as MODEL_DIR/denoiser.json.
#pragma once

#include <string>

namespace mdvae {

struct DenoiserConfig {
  // "joints3d": y_t = the 22 body joints (cm, canonical), states from per-frame IK;
  // "smpl": AMASS-format parameters, states via StateFromSequence (y_t = their FK joints).
  std::string observation = "joints3d";
  int observation_dim = 66;  // 22 joints x 3
  int predictor_hidden = 0;  // LSTM / MLP width of the two predictors; 0 = the prior's lstm_hidden
  // Noise prior IG(lambda/2, lambda/2 * s^2) per coordinate, s = noise_prior_scale_cm. As a
  // scale mixture, y - M(x) is then Student-t with lambda degrees of freedom and scale s:
  // lambda = 2 is the weakest prior whose posterior still has alpha > 1 after one residual
  // (alpha = 1.5): heavy tails, so outliers and 4 cm noise both stay explainable.
  double noise_prior_lambda = 2.0;
  double noise_prior_scale_cm = 1.0;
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
