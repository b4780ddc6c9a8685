// Fixtures shared by the denoising benchmarks: the open body, a noisy synthetic walk as a
// joint observation, and a denoiser with random weights whose inference settings are the
// shipped model's (canonical frames from a 3-frame smoothing, so the second IK is counted, and the temporal fusion).
#pragma once

#include <torch/torch.h>

#include <string>

#include "bench_walk.h"
#include "config/denoiser_config.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "motion/motion_state.h"
#include "config/dvae_config.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae::bench {

inline const BodyModel& OpenBody() {
  static const BodyModel body(MakeOpenBody());
  return body;
}

// n frames of SyntheticWalk(n, phase) as joints with sigma metres of Gaussian noise, all observed.
inline Observation NoisyWalkObservation(int64_t n, double phase, double sigma = 0.04) {
  Observation o;
  o.joints = SequenceJoints(SyntheticWalk(n, phase), OpenBody()).to(torch::kFloat64);
  o.joints = o.joints + sigma * torch::randn_like(o.joints);
  o.mask = torch::ones({n, 22}, torch::kBool);
  o.fps = 30.0;
  return o;
}

inline MotionDenoiser RandomDenoiser(const std::string& config) {
  torch::manual_seed(0);
  DenoiserConfig d;
  d.canonical_sigma_frames = kFinetuneCanonicalSigmaFrames;
  d.fusion_observation_sigma_frames = kFinetuneFusionObservationSigmaFrames;
  d.fusion_decoder_sigma_frames = kFinetuneFusionDecoderSigmaFrames;
  MotionDenoiser m(MotionDvae(LoadDvaeConfig(config)), d);
  m->eval();
  return m;
}

}  // namespace mdvae::bench
