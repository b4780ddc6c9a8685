// Where regression-mode time goes: each stage of RegressionDenoiseBatch timed alone, on the
// same input as denoise_bench's BM_DenoiseBatched (64 clips of 300 frames, random `cpu`
// weights, open body, 4 cm joint noise), stride 30, all intra-op threads:
//  - BM_StageClipFromObservation: PrepareObservation, betas from bone lengths, joint IK,
//    state packing, the smoothed observation's IK (canonical frames), for every clip;
//  - BM_StageWindows: MakeClipWindows (canonicalisation) + ConcatBatches;
//  - BM_StageNetworks: MotionDenoiser::Forward over every window (one batch);
//  - BM_StageStateJoints: M_beta of the decoded states (StateJointsCm);
//  - BM_StageAssemble: AssembleDenoiseResult + ToInputRate for every clip.
// items_per_second = output frames per second of that stage alone.
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include "bench_denoise_fixtures.h"
#include "denoise/denoise_result_assembly.h"
#include "denoise/regression_denoise.h"
#include "denoise/state_joints.h"
#include "denoise/variance_fusion.h"
#include "motion/motion_state.h"
#include "prior/dvae_config.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

constexpr int64_t kClips = 64, kFrames = 300, kStride = 30;

const BodyModel& Body() { return bench::OpenBody(); }

MotionDenoiser& Model() {
  static MotionDenoiser model = bench::RandomDenoiser("cpu");
  return model;
}

const std::vector<Observation>& Observations() {
  static const std::vector<Observation> obs = [] {
    std::vector<Observation> v;
    for (int64_t k = 0; k < kClips; ++k) v.push_back(bench::NoisyWalkObservation(kFrames, 0.37 * k));
    return v;
  }();
  return obs;
}

std::vector<ObservationClip> Clips() {
  std::vector<ObservationClip> clips;
  for (const auto& o : Observations()) clips.push_back(ClipFromObservation(o, Body(), "bench", ResolveIkOptions({}, Model()->config())));
  return clips;
}

const std::vector<ObservationClip>& CachedClips() {
  static const std::vector<ObservationClip> clips = Clips();
  return clips;
}

std::vector<ClipWindows> Windows() {
  std::vector<ClipWindows> w;
  for (const auto& c : CachedClips()) w.push_back(MakeClipWindows(c, Model()->config().window, kStride, true));
  return w;
}

DenoiserBatch Batch(const std::vector<ClipWindows>& w) {
  std::vector<DenoiserBatch> b;
  for (const auto& x : w) b.push_back(x.batch);
  return ConcatBatches(b);
}

void Frames(benchmark::State& state) { state.SetItemsProcessed(state.iterations() * kClips * kFrames); }

void BM_StageClipFromObservation(benchmark::State& state) {
  Observations();
  for (auto _ : state) benchmark::DoNotOptimize(Clips());
  Frames(state);
}

void BM_StageWindows(benchmark::State& state) {
  CachedClips();
  torch::NoGradGuard no_grad;
  for (auto _ : state) benchmark::DoNotOptimize(Batch(Windows()));
  Frames(state);
}

void BM_StageNetworks(benchmark::State& state) {
  torch::NoGradGuard no_grad;
  const DenoiserBatch batch = Batch(Windows());
  for (auto _ : state) benchmark::DoNotOptimize(Model()->Forward(batch, false));
  state.counters["windows"] = static_cast<double>(batch.states.size(0));
  Frames(state);
}

void BM_StageStateJoints(benchmark::State& state) {
  torch::NoGradGuard no_grad;
  const DenoiserBatch batch = Batch(Windows());
  const DenoiserOutput out = Model()->Forward(batch, false);
  const auto x = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);
  for (auto _ : state) benchmark::DoNotOptimize(StateJointsCm(Body(), x, batch.betas));
  Frames(state);
}

void BM_StageAssemble(benchmark::State& state) {
  torch::NoGradGuard no_grad;
  const std::vector<ClipWindows> windows = Windows();
  const DenoiserBatch batch = Batch(windows);
  const DenoiserOutput out = Model()->Forward(batch, false);
  WindowEstimates e;
  e.states = torch::cat({out.x0.mu.unsqueeze(1), out.mu_x}, 1);
  e.decoded = StateJointsCm(Body(), e.states, batch.betas);
  const auto v = InverseGammaMean(out.noise.alpha, out.noise.beta);
  e.fused = FuseEstimate(e.decoded, batch.y, batch.mask, v, 1.0);
  e.variance = v.reshape({v.size(0), v.size(1), 22, 3}).mean(-1);
  for (auto _ : state) {
    int64_t first = 0;
    for (size_t c = 0; c < windows.size(); ++c) {
      benchmark::DoNotOptimize(ToInputRate(AssembleDenoiseResult(CachedClips()[c], windows[c], e,
                                                                   FusionOptionsOf(Model()->config()), first), 30.0, kFrames));
      first += static_cast<int64_t>(windows[c].starts.size());
    }
  }
  Frames(state);
}

BENCHMARK(BM_StageClipFromObservation)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageWindows)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageNetworks)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageStateJoints)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_StageAssemble)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
