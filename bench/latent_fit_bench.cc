// Optimisation-mode speed (fitting/latent_fit.h) with random weights on data/body/neutral.npz,
// one 1-s clip (30 frames at 30 Hz = one window, T = 29), for the "cpu" and "paper" configs:
//  - BM_LatentFitForwardBackward: one LatentFitProblem::Evaluate with gradient, i.e. one
//    forward + backward pass through decoder, prior and body (the per-iteration floor);
//  - BM_LatentFitCost: the cost alone (forward pass, no graph);
//  - BM_LatentFitSolve/I: FitClipLatents from the regression warm start with at most I
//    iterations; counters: iterations, gradient evaluations, seconds per iteration, and
//    per_iter_over_fb = seconds per iteration / seconds of one forward+backward (goal <= 1.5).
// Wall clock; the machine's load changes the numbers (run with --benchmark_repetitions).
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <map>

#include "denoise/observation_clip.h"
#include "fitting/latent_fit.h"
#include "motion/motion_state.h"
#include "prior/dvae_config.h"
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

Fixture& Get(const std::string& config) {
  static std::map<std::string, Fixture> cache;
  auto it = cache.find(config);
  if (it != cache.end()) return it->second;
  Fixture f;
  f.model = RandomDenoiser(config);
  Observation o;
  torch::manual_seed(1);
  o.joints = SequenceJoints(bench::SyntheticWalk(30), Body()).to(torch::kFloat64);
  o.joints = o.joints + 0.01 * torch::randn_like(o.joints);  // 1 cm
  o.mask = torch::ones({30, 22}, torch::kBool);
  o.fps = 30.0;
  const ObservationClip clip = ClipFromObservation(o, Body(), "bench");
  f.windows = MakeClipWindows(clip, f.model->config().window, 15, true);
  return cache.emplace(config, std::move(f)).first->second;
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
  Fixture& f = Get(config);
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
  options.max_iterations = static_cast<int>(state.range(0));
  options.log = false;
  LatentFitSummary last;
  for (auto _ : state) {
    last = FitClipLatents(f.model, Body(), f.windows.batch, options).summary;
  }
  torch::Tensor x0, z;
  WarmStartLatents(f.model, Body(), f.windows.batch, LatentWarmStart::kRegression, &x0, &z);
  const LatentFitProblem p(f.model->dvae(), Body(), f.windows.batch, LatentNoiseModel{});
  const double fb = ForwardBackwardSeconds(p, p.Pack(x0, z), 5);
  const double per_iter = last.solve_seconds / std::max(1, last.iterations);
  state.counters["iterations"] = last.iterations;
  state.counters["gradients"] = last.gradient_evaluations;
  state.counters["solve_s"] = last.solve_seconds;
  state.counters["s_per_iter"] = per_iter;
  state.counters["fb_s"] = fb;
  state.counters["per_iter_over_fb"] = per_iter / fb;
  state.counters["cost_drop"] = last.initial_cost - last.final_cost;
}

BENCHMARK_CAPTURE(BM_LatentFitForwardBackward, cpu, std::string("cpu"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitCost, cpu, std::string("cpu"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitSolve, cpu, std::string("cpu"))
    ->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_LatentFitForwardBackward, paper, std::string("paper"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitCost, paper, std::string("paper"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LatentFitSolve, paper, std::string("paper"))
    ->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
