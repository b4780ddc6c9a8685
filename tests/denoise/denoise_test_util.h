// Shared fixtures of the denoiser tests: a tiny Motion-DVAE over the real 201-d state, the
// open body, and smooth synthetic motions.
#pragma once

#include <torch/torch.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "denoise/denoiser_checkpoint.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "motion/motion_sequence.h"
#include "motion/motion_state.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"
#include "smpl/toy_models.h"

namespace mdvae::denoise_test {

inline DvaeConfig TinyDvaeConfig() {
  DvaeConfig c;
  c.name = "denoise-test";
  c.state_dim = 201;
  c.latent_dim = 4;
  c.lstm_hidden = 16;
  c.mlp_hidden = 64;  // 4 channels per GroupNorm group
  c.window = 6;
  return c;
}

inline DenoiserConfig TinyDenoiserConfig() {
  DenoiserConfig c;
  c.window = 6;
  c.stride = 3;
  return c;
}

// posterior_state: the prior's posterior chain ("encoder", "decoder" or "residual").
inline MotionDenoiser TinyDenoiser(int seed = 1, const std::string& posterior_state = "encoder") {
  torch::manual_seed(seed);
  DvaeConfig c = TinyDvaeConfig();
  c.posterior_state = posterior_state;
  return MotionDenoiser(MotionDvae(c), TinyDenoiserConfig());
}

// A denoiser folder as `mdvae finetune` writes it (dir/best.npz) holding TinyDenoiser().
inline void WriteTinyDenoiserFolder(const std::string& dir) {
  std::filesystem::create_directories(dir);
  MotionDenoiser model = TinyDenoiser();
  SaveDenoiser(dir + "/best.npz", model, 1);
}

// The project's open body (a real 24-joint skeleton); the joints-only FK path the
// denoiser uses never touches its mesh, so it is cheap.
inline BodyModel TinyBody() {
  static const BodyModel body(MakeOpenBody());
  return body;
}

// A smooth motion: standing up (y-up rest turned to z-up), slowly turning and walking.
inline MotionSequence SyntheticMotion(int64_t n, double fps = 30.0, double phase = 0.0) {
  MotionSequence s;
  const auto t = torch::arange(n, torch::kFloat64) / fps + phase;
  auto ro = torch::zeros({n, 3}, torch::kFloat64);
  // Rotation about x by +90 deg then a yaw; small-angle composition is enough here.
  ro.select(1, 0).fill_(M_PI / 2);
  ro.select(1, 2).copy_(0.3 * torch::sin(t));
  s.root_orient = ro;
  auto pb = torch::zeros({n, 63}, torch::kFloat64);
  for (int64_t j = 0; j < 21; ++j) {
    pb.select(1, 3 * j).copy_(0.3 * torch::sin(2.0 * t + 0.4 * j));
    pb.select(1, 3 * j + 2).copy_(0.15 * torch::cos(1.5 * t + 0.2 * j));
  }
  s.pose_body = pb;
  s.trans = torch::stack({0.5 * t, 0.2 * torch::sin(t), torch::full_like(t, 0.9)}, 1);
  s.betas = torch::zeros({0}, torch::kFloat64);
  s.fps = fps;
  return s;
}

// Observed joints of a motion plus i.i.d. Gaussian noise (metres).
inline Observation NoisyJointObservation(const MotionSequence& seq, const BodyModel& body, double sigma,
                                    int seed = 3) {
  Observation o;
  o.joints = SequenceJoints(seq, body).to(torch::kFloat64);
  o.gt_joints = o.joints.clone();
  torch::manual_seed(seed);
  o.joints = o.joints + sigma * torch::randn_like(o.joints);
  o.mask = torch::ones({seq.num_frames(), 22}, torch::kBool);
  o.fps = seq.fps;
  o.protocol = "gaussian sigma";
  return o;
}

}  // namespace mdvae::denoise_test
