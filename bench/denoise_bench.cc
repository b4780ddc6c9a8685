// Regression-mode denoising speed with random weights on the open body:
//  - BM_DenoiseNetwork: the network pass (DenoiseClip: windows, forward, fusion, stitching) on
//    prepared 30 Hz clips, 16 clips x 300 frames batched, for the "cpu" and "paper" configs;
//  - BM_DenoiseEndToEnd: RegressionDenoise of one 1 s clip (30 frames) from raw joints,
//    IK included (the latency a user sees per short clip).
// Counters: frames/s (items_per_second) per wall-clock second.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <cmath>

#include "denoise/regression_denoise.h"
#include "motion/motion_state.h"
#include "prior/dvae_config.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

const BodyModel& Body() {
  static const BodyModel body(MakeOpenBody());
  return body;
}

MotionSequence Walk(int64_t n, double phase) {
  MotionSequence s;
  const auto t = torch::arange(n, torch::kFloat64) / 30.0 + phase;
  s.root_orient = torch::zeros({n, 3}, torch::kFloat64);
  s.root_orient.select(1, 0).fill_(M_PI / 2);
  s.pose_body = 0.2 * torch::sin(2.0 * t.unsqueeze(1) + torch::arange(63, torch::kFloat64) * 0.1);
  s.trans = torch::stack({0.5 * t, torch::zeros_like(t), torch::full_like(t, 0.9)}, 1);
  s.betas = torch::zeros({0}, torch::kFloat64);
  s.fps = 30.0;
  return s;
}

Observation Noisy(int64_t n, double phase) {
  Observation o;
  o.joints = SequenceJoints(Walk(n, phase), Body()).to(torch::kFloat64);
  o.joints = o.joints + 0.04 * torch::randn_like(o.joints);
  o.mask = torch::ones({n, 22}, torch::kBool);
  o.fps = 30.0;
  return o;
}

MotionDenoiser RandomDenoiser(const std::string& config) {
  torch::manual_seed(0);
  DenoiserConfig d;
  return MotionDenoiser(MotionDvae(LoadDvaeConfig(config)), d);
}

void BM_DenoiseNetwork(benchmark::State& state, const std::string& config) {
  MotionDenoiser model = RandomDenoiser(config);
  const int64_t clips = 16, frames = 300;
  JointIkOptions ik;
  ik.iterations = 20;
  std::vector<ObservationClip> prepared;
  for (int64_t k = 0; k < clips; ++k) {
    prepared.push_back(ClipFromObservation(Noisy(frames, k), Body(), "bench", ik));
  }
  DenoiseOptions options;
  options.batch_size = 1024;
  for (auto _ : state) {
    for (const auto& clip : prepared) benchmark::DoNotOptimize(DenoiseClip(model, Body(), clip, options));
  }
  state.SetItemsProcessed(state.iterations() * clips * frames);
}

void BM_DenoiseEndToEnd(benchmark::State& state, const std::string& config) {
  MotionDenoiser model = RandomDenoiser(config);
  const Observation obs = Noisy(30, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(RegressionDenoise(model, Body(), obs, "bench"));
  state.SetItemsProcessed(state.iterations() * 30);
}

BENCHMARK_CAPTURE(BM_DenoiseNetwork, cpu, std::string("cpu"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_DenoiseNetwork, paper, std::string("paper"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_DenoiseEndToEnd, cpu_1s_clip, std::string("cpu"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_DenoiseEndToEnd, paper_1s_clip, std::string("paper"))->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
