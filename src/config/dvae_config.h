// Hyper-parameters of a Motion-DVAE model (network sizes) and of its training
// (batch, epochs, learning rate), stored as a flat JSON file. Named configs
// ("paper", "cpu", "tiny") are configs/<name>.json in the source tree.
#pragma once

#include <string>

namespace mdvae {

struct DvaeConfig {
  bool offset_output() const { return decoder_output == "offset"; }
  bool velocity_output() const { return decoder_output == "velocity"; }
  std::string name = "paper";
  std::string comment;     // free text: why these sizes
  int state_dim = 201;     // D, the size of one frame's state x_t (motion/motion_state.h)
  int latent_dim = 48;     // Z, the size of z_t
  int lstm_hidden = 1024;  // H, every LSTM's hidden (and cell) size
  int mlp_hidden = 1024;   // hidden width of every MLP; divisible by 16 (GroupNorm groups)
  int window = 30;         // T, frames after x0 in a training window (windows hold T+1 frames)
  int batch_size = 64;
  int epochs = 200;
  double learning_rate = 1e-4;  // Adamax, as HuMoR
  // How d_x's output becomes mu_x (seed Eq. 1 writes mu_x = d_x(h_t)):
  //  "absolute": mu_x(t) = mean + std * d_x(h_t), the seed's form;
  //  "offset":   mu_x(t) = x0 + std * d_x(h_t), the same network read as a displacement from
  //              the window's first frame. Still a function of (h_t, x0), so p(x_t | z_{1:t}, x0)
  //              keeps its form; the decoder no longer has to carry x0 through d_ini and the
  //              LSTM to reproduce it (see docs/ARCHITECTURE.md, "Decoder output").
  //  "velocity": mu_x(t) = x0 + sum_{s<=t} (step_mean + step_std * d_x(h_s)), d_x read as
  //              the step from frame s-1 to s, scaled by the training steps' spread (docs/prior.md).
  // Configs without the key are "absolute" (checkpoints written before the key existed).
  std::string decoder_output = "absolute";
  // Which recurrent state e_glob reads beside h^data_t (seed Eq. 2 writes h^lat_{t-1}):
  //  "encoder": h^lat_{t-1} = e_lat(h^lat_{t-2}, z_{t-1}), the encoder's own LSTM over z;
  //  "decoder": the decoder's h_{t-1} = d_h(h_{t-2}, z_{t-1}) from d_ini(x0). Both are
  //             functions of (z_{1:t-1}, x0), so q keeps the seed's conditioning; the decoder's
  //             state tells the posterior where the decoded motion already is, so it can
  //             correct the drift instead of re-deriving it (docs/prior.md, "Ablations").
  //  "residual": as "decoder", and e_glob also reads (x_t - mu_x(t-1)) / scale, how far the
  //             frame to explain is from where the decoded motion stands (scale: the steps'
  //             std for "velocity", the state's std otherwise). mu_x(t-1) is a function of
  //             (z_{1:t-1}, x0), so q(z_t | z_{1:t-1}, x_{t:T}, x0) keeps the seed's
  //             conditioning; the posterior reads the error it has to encode instead of
  //             inferring it from two recurrences (docs/prior.md, "Ablations").
  // The denoiser (MotionDenoiser and its lean RegressionNetwork) runs all three chains.
  std::string posterior_state = "encoder";
  bool posterior_from_decoder() const { return posterior_state == "decoder" || posterior_state == "residual"; }
  bool posterior_reads_residual() const { return posterior_state == "residual"; }

  // Throws mdvae::Error("<where>: ...") on non-positive sizes, an mlp_hidden
  // that is not a multiple of the 16 GroupNorm groups or an unknown decoder_output.
  void Validate(const std::string& where) const;
};

// Parses the flat JSON object; keys absent keep their defaults, unknown keys
// are an error (a typo would otherwise silently train the wrong model).
DvaeConfig DvaeConfigFromJson(const std::string& text, const std::string& where);
std::string DvaeConfigToJson(const DvaeConfig& config);

// "paper" -> <source>/configs/paper.json where <source> is $MDVAE_SOURCE_DIR
// or else the compiled-in source directory; anything containing '/' or
// ending in ".json" is a path. Throws "<name>: unknown config ..." otherwise.
std::string ResolveDvaeConfigPath(const std::string& name_or_path);
DvaeConfig LoadDvaeConfig(const std::string& name_or_path);
void SaveDvaeConfig(const std::string& path, const DvaeConfig& config);  // atomic

}  // namespace mdvae
