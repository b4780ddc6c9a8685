// Where regression-mode time goes: each stage of a regression Denoise timed alone, on the
// same inputs as denoise_bench (64 clips of 300 frames, and one 1-s clip; random `cpu`
// weights, open body, 4 cm joint noise), stride 30, all intra-op threads:
//  - BM_StageClipFromObservation: PrepareObservation, betas from bone lengths, joint IK,
//    state packing, the smoothed observation's IK (canonical frames), for every clip;
//  - BM_StageWindows: MakeClipWindows (canonicalisation) + ConcatBatches;
//  - BM_StageNetworks: MotionDenoiser::Forward over every window (one batch, LibTorch ops);
//  - BM_StageNetworksLean: the same through ForwardRegression (what regression mode runs),
//    on one thread or split over two (net_threads);
//  - BM_StageStateJoints: M_beta of the decoded states (StateJointsCm);
//  - BM_StageAssemble: AssembleDenoiseResult + ToInputRate for every clip.
// items_per_second = output frames per second of that stage alone.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <map>

#include "bench_denoise_fixtures.h"
#include "denoise/denoise_result_assembly.h"
#include "config/inference_options.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
#include "motion/motion_state.h"
#include "config/dvae_config.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

constexpr int64_t kStride = 30;

const BodyModel& Body() { return bench::OpenBody(); }

MotionDenoiser& Model() {
  static MotionDenoiser model = bench::RandomDenoiser("cpu");
  return model;
}

// The input of one case: `clips` noisy walks of `frames` frames, their clips and windows.
struct StageInput {
  int64_t clips = 0, frames = 0;
  std::vector<Observation> observations;
  std::vector<ObservationClip> prepared;
  std::vector<ClipWindows> windows;
  DenoiserBatch batch;
};

std::vector<ObservationClip> Clips(const std::vector<Observation>& observations) {
  std::vector<ObservationClip> clips;
  const double sigma = Model()->config().canonical_sigma_frames;
  for (const auto& o : observations) clips.push_back(ClipFromObservation(o, Body(), "bench", {}, sigma));
  return clips;
}

std::vector<ClipWindows> Windows(const std::vector<ObservationClip>& clips) {
  std::vector<ClipWindows> w;
  for (const auto& c : clips) w.push_back(MakeClipWindows(c, Model()->config().window, kStride, true));
  return w;
}

DenoiserBatch Batch(const std::vector<ClipWindows>& w) {
  std::vector<DenoiserBatch> b;
  for (const auto& x : w) b.push_back(x.batch);
  return b.size() == 1 ? b[0] : ConcatBatches(b);
}

// args: clips, frames per clip. Built once per case.
const StageInput& Input(const benchmark::State& state) {
  static std::map<std::pair<int64_t, int64_t>, StageInput> cache;
  const auto key = std::make_pair(state.range(0), state.range(1));
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  torch::NoGradGuard no_grad;
  StageInput in;
  in.clips = key.first;
  in.frames = key.second;
  for (int64_t k = 0; k < in.clips; ++k) in.observations.push_back(bench::NoisyWalkObservation(in.frames, 0.37 * k));
  in.prepared = Clips(in.observations);
  in.windows = Windows(in.prepared);
  in.batch = Batch(in.windows);
  return cache.emplace(key, std::move(in)).first->second;
}

void Frames(benchmark::State& state, const StageInput& in) {
  state.SetItemsProcessed(state.iterations() * in.clips * in.frames);
}

void BM_StageClipFromObservation(benchmark::State& state) {
  const StageInput& in = Input(state);
  for (auto _ : state) benchmark::DoNotOptimize(Clips(in.observations));
  Frames(state, in);
}

void BM_StageWindows(benchmark::State& state) {
  const StageInput& in = Input(state);
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(Batch(Windows(in.prepared)));
  Frames(state, in);
}

void BM_StageNetworks(benchmark::State& state) {
  const StageInput& in = Input(state);
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(Model()->Forward(in.batch, false));
  state.counters["windows"] = static_cast<double>(in.batch.states.size(0));
  Frames(state, in);
}

// The same forward through the lean path regression mode runs (denoise/internal/regression_network.h).
void BM_StageNetworksLean(benchmark::State& state) {
  const StageInput& in = Input(state);
  torch::NoGradGuard no_grad;
  const int threads = static_cast<int>(state.range(2));
  for (auto _ : state) benchmark::DoNotOptimize(Model()->ForwardRegression(in.batch, threads));
  state.counters["windows"] = static_cast<double>(in.batch.states.size(0));
  Frames(state, in);
}

void BM_StageStateJoints(benchmark::State& state) {
  const StageInput& in = Input(state);
  torch::NoGradGuard no_grad;
  const DenoiserOutput out = Model()->Forward(in.batch, false);
  const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);
  for (auto _ : state) benchmark::DoNotOptimize(StateJointsCm(Body(), x, in.batch.betas));
  Frames(state, in);
}

void BM_StageAssemble(benchmark::State& state) {
  const StageInput& in = Input(state);
  torch::NoGradGuard no_grad;
  const DenoiserOutput out = Model()->Forward(in.batch, false);
  WindowEstimates e;
  e.states = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);
  e.decoded = StateJointsCm(Body(), e.states, in.batch.betas);
  const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);
  e.fused = FuseEstimate(e.decoded, in.batch.y, in.batch.mask, v, 1.0);
  e.variance = v.reshape({v.size(0), v.size(1), 22, 3}).mean(-1);
  const TemporalFusionOptions fusion = FusionOptionsOf(InferenceOptionsOf(Model()->config()));
  for (auto _ : state) {
    int64_t first = 0;
    for (size_t c = 0; c < in.windows.size(); ++c) {
      benchmark::DoNotOptimize(
          ToInputRate(AssembleDenoiseResult(in.prepared[c], in.windows[c], e, fusion, first), 30.0, in.frames));
      first += static_cast<int64_t>(in.windows[c].starts.size());
    }
  }
  Frames(state, in);
}

// 64 clips of 300 frames (denoise_bench's batched case) and one 1-s clip (its latency case).
#define MDVAE_STAGE(name) \
  BENCHMARK(name)->ArgNames({"clips", "frames"})->Args({64, 300})->Args({1, 30})->Unit(benchmark::kMillisecond)->UseRealTime()
MDVAE_STAGE(BM_StageClipFromObservation);
MDVAE_STAGE(BM_StageWindows);
MDVAE_STAGE(BM_StageNetworks);
// Third argument: the threads each forward pass is split over (DenoiseOptions::network_threads).
BENCHMARK(BM_StageNetworksLean)
    ->ArgNames({"clips", "frames", "net_threads"})
    ->Args({64, 300, 1})
    ->Args({1, 30, 1})
    ->Args({1, 30, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
MDVAE_STAGE(BM_StageStateJoints);
MDVAE_STAGE(BM_StageAssemble);

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
