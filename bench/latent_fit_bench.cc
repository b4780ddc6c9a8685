// Optimisation-mode speed (denoise/latent_fit.h) with random weights on data/body/neutral.npz,
// one 1-s clip (30 frames at 30 Hz = one window, T = 29), for the "cpu" and "paper" configs:
//  - BM_LatentFitForwardBackward/<frames>: one LatentFitProblem::Evaluate with gradient, i.e.
//    one forward + backward pass through decoder, prior and body (the per-iteration floor), for a
//    1-s clip (30 frames, one window) and a 10-s take (300 frames: 19 windows at stride 15 in one
//    batch; s_per_window shows what batching saves);
//  - BM_LatentFitCost: the cost alone (forward pass, no graph);
//  - BM_LatentFitSolve/I: FitClipLatents from the regression warm start with at most I
//    iterations; counters: iterations, gradient evaluations, seconds per iteration, and
//    per_iter_over_fb = seconds per iteration / seconds of one forward+backward (goal <= 1.5).
//  - BM_ShippedModelBudget/I: the shipped model (data/models/default) on one second (frames
//    30..59) of each committed sample clip (data/samples: 4 cm and estimator noise),
//    optimize-mode Denoise with at most I iterations; counters: solve_s, cost_drop_share (the
//    share of the 100-iteration cost drop reached), fused and decoded MPJPE (mm) against the
//    sample's ground truth: how many iterations the accuracy of 100 needs.
// Wall clock; the machine's load changes the numbers (run with --benchmark_repetitions).
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <map>

#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation_clip.h"
#include "denoise/denoise.h"
#include "denoise/latent_fit.h"
#include "motion/motion_state.h"
#include "config/dvae_config.h"
#include "prior/state_normalizer.h"
#include "bench_walk.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

const BodyModel& Body() {
  static const BodyModel body = BodyModel::Load(std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz");
  return body;
}

// Random weights; the normaliser centred on the walk so that decoded bodies are plausible.
MotionDenoiser RandomDenoiser(const std::string& config) {
  torch::manual_seed(0);
  MotionDenoiser model(MotionDvae(LoadDvaeConfig(config)), DenoiserConfig());
  StateStatistics stats;
  stats.mean = StateFromSequence(bench::SyntheticWalk(30), Body(), torch::kFloat32).mean(0);
  stats.std = torch::full({StateLayout::kDim}, 3.0);
  model->dvae()->SetStateStatistics(stats);
  model->eval();
  return model;
}

struct Fixture {
  MotionDenoiser model{nullptr};
  ClipWindows windows;
};

// One clip of `frames` frames (30 = one 1-s window; longer: windows at stride 15, solved as one batch).
Fixture& Get(const std::string& config, int64_t frames = 30) {
  static std::map<std::pair<std::string, int64_t>, Fixture> cache;
  auto it = cache.find({config, frames});
  if (it != cache.end()) return it->second;
  Fixture f;
  f.model = RandomDenoiser(config);
  Observation o;
  torch::manual_seed(1);
  o.joints = SequenceJoints(bench::SyntheticWalk(frames), Body()).to(torch::kFloat64);
  o.joints = o.joints + 0.01 * torch::randn_like(o.joints);  // 1 cm
  o.mask = torch::ones({frames, 22}, torch::kBool);
  o.fps = 30.0;
  const ObservationClip clip = ClipFromObservation(o, Body(), "bench");
  f.windows = MakeClipWindows(clip, f.model->config().window, 15, true);
  return cache.emplace(std::make_pair(config, frames), std::move(f)).first->second;
}

double ForwardBackwardSeconds(const LatentFitProblem& p, const std::vector<double>& x, int reps) {
  std::vector<double> g(x.size());
  double cost = 0;
  p.Evaluate(x.data(), &cost, g.data());  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) p.Evaluate(x.data(), &cost, g.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

void BM_LatentFitForwardBackward(benchmark::State& state, const std::string& config) {
  Fixture& f = Get(config, state.range(0));
  torch::Tensor x0, z;
  WarmStartLatents(f.model, Body(), f.windows.batch, LatentWarmStart::kRegression, &x0, &z);
  const LatentFitProblem p(f.model->dvae(), Body(), f.windows.batch, LatentNoiseModel{});
  const std::vector<double> x = p.Pack(x0, z);
  std::vector<double> g(x.size());
  double cost = 0;
  for (auto _ : state) {
    p.Evaluate(x.data(), &cost, g.data());
    benchmark::DoNotOptimize(cost);
  }
  state.counters["parameters"] = static_cast<double>(x.size());
  state.counters["windows"] = static_cast<double>(p.windows());
  // Per window: flat when the batch is BLAS-bound, the 1-window time when weights are re-streamed.
  state.counters["s_per_window"] = benchmark::Counter(static_cast<double>(p.windows()),
                                                      benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
}

void BM_LatentFitCost(benchmark::State& state, const std::string& config) {
  Fixture& f = Get(config);
  torch::Tensor x0, z;
  WarmStartLatents(f.model, Body(), f.windows.batch, LatentWarmStart::kRegression, &x0, &z);
  const LatentFitProblem p(f.model->dvae(), Body(), f.windows.batch, LatentNoiseModel{});
  const std::vector<double> x = p.Pack(x0, z);
  double cost = 0;
  for (auto _ : state) {
    p.Evaluate(x.data(), &cost, nullptr);
    benchmark::DoNotOptimize(cost);
  }
}

void BM_LatentFitSolve(benchmark::State& state, const std::string& config) {
  Fixture& f = Get(config);
  LatentFitOptions options;
  options.solver.max_num_iterations = static_cast<int>(state.range(0));
  options.log = false;
  LatentFitSummary last;
  for (auto _ : state) {
    last = FitClipLatents(f.model, Body(), f.windows.batch, options).summary;
  }
  torch::Tensor x0, z;
  WarmStartLatents(f.model, Body(), f.windows.batch, LatentWarmStart::kRegression, &x0, &z);
  const LatentFitProblem p(f.model->dvae(), Body(), f.windows.batch, LatentNoiseModel{});
  const double fb = ForwardBackwardSeconds(p, p.Pack(x0, z), 5);
  const double per_iter = last.solver.total_time_in_seconds / std::max(1, last.iterations());
  state.counters["iterations"] = last.iterations();
  state.counters["gradients"] = last.solver.num_gradient_evaluations;
  state.counters["solve_s"] = last.solver.total_time_in_seconds;
  state.counters["s_per_iter"] = per_iter;
  state.counters["fb_s"] = fb;
  state.counters["per_iter_over_fb"] = per_iter / fb;
  state.counters["cost_drop"] = last.initial_cost - last.final_cost;
}

struct ShippedCase {
  Observation obs;
  double initial_cost = 0, cost_at_100 = 0;
};

MotionDenoiser& ShippedModel() {
  static MotionDenoiser model = LoadDenoiserFolder(std::string(MDVAE_SOURCE_DIR) + "/data/models/default");
  return model;
}

const std::vector<ShippedCase>& ShippedCases() {
  static const std::vector<ShippedCase> cases = [] {
    std::vector<ShippedCase> v;
    for (const char* name : {"dataset-1_bye_active_001_joints-gaussian", "dataset-1_bye_active_001_estimator"}) {
      Observation o = ReadObservation(std::string(MDVAE_SOURCE_DIR) + "/data/samples/" + name + ".npz");
      o.joints = o.joints.narrow(0, 30, 30).contiguous();
      o.mask = o.mask.narrow(0, 30, 30).contiguous();
      o.gt_joints = o.gt_joints.narrow(0, 30, 30).contiguous();
      DenoiseOptions options;
      options.mode = DenoiseMode::kOptimize;
      options.latent_fit.log = false;
      DenoiseSummary s;
      Denoise(ShippedModel(), Body(), o, name, options, &s);  // 100 iterations
      v.push_back({o, s.latent_fit.initial_cost, s.latent_fit.final_cost});
    }
    return v;
  }();
  return cases;
}

double MpjpeMm(const torch::Tensor& a, const torch::Tensor& b) {
  return 1000.0 * (a - b).norm(2, -1).mean().item<double>();
}

void BM_ShippedModelBudget(benchmark::State& state) {
  const auto& cases = ShippedCases();
  DenoiseOptions options;
  options.mode = DenoiseMode::kOptimize;
  options.latent_fit.solver.max_num_iterations = static_cast<int>(state.range(0));
  options.latent_fit.log = false;
  double solve = 0, share = 0, fused = 0, decoded = 0;
  for (auto _ : state) {
    solve = share = fused = decoded = 0;
    for (const ShippedCase& c : cases) {
      DenoiseSummary summary;
      const DenoiseResult r = Denoise(ShippedModel(), Body(), c.obs, "sample", options, &summary);
      const LatentFitSummary& s = summary.latent_fit;
      solve += s.solver.total_time_in_seconds / cases.size();
      share += (c.initial_cost - s.final_cost) / (c.initial_cost - c.cost_at_100) / cases.size();
      fused += MpjpeMm(r.joints, c.obs.gt_joints) / cases.size();
      decoded += MpjpeMm(r.decoded_joints, c.obs.gt_joints) / cases.size();
    }
  }
  state.counters["solve_s"] = solve;
  state.counters["cost_drop_share"] = share;
  state.counters["fused_mpjpe_mm"] = fused;
  state.counters["decoded_mpjpe_mm"] = decoded;
}

BENCHMARK(BM_ShippedModelBudget)->Arg(5)->Arg(10)->Arg(20)->Arg(30)->Arg(50)->Arg(100)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
// Arg: frames of the clip (30: one window; 300: a 10-s take, 19 windows at stride 15).
BENCHMARK_CAPTURE(BM_LatentFitForwardBackward, cpu, std::string("cpu"))->Arg(30)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitCost, cpu, std::string("cpu"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitSolve, cpu, std::string("cpu"))
    ->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_LatentFitForwardBackward, paper, std::string("paper"))->Arg(30)->Arg(300)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitCost, paper, std::string("paper"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitSolve, paper, std::string("paper"))
    ->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
