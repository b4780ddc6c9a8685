// Regression-mode denoising speed with random weights on the open body, END TO END from
// joint observations: PrepareObservation, the analytic joint IK (or LBFGS refinement),
// state packing, the smoothed observation's IK for the canonical frames (as the shipped
// model: bench_denoise_fixtures.h), windows, both predictors, encoder, decoder, body joints (M_beta),
// variance fusion, stitching.
//  - BM_DenoiseBatched/<config>/<clips>/<stride>/<ik iterations>: regression Denoise over
//    many clips of 300 frames (their windows share forward passes of DenoiseOptions::batch_size);
//  - BM_DenoiseOneClip/<config>/<threads>/<ik iterations>: regression Denoise of one 1 s
//    clip (30 frames = one window), the latency a user sees per short clip.
// Counters: items_per_second = output frames per wall-clock second; net_GFLOPs = the
// network's matmul FLOPs (NetworkFlopsPerWindow) per wall-clock second over the whole
// end-to-end time (so a lower bound on the network part's own rate).
// Threads: an argument of each case (at::set_num_threads). The CPU column is the whole
// process's CPU time (MeasureProcessCPUTime): on a shared machine, frames / CPU second is
// what an otherwise idle core would give.
#include <benchmark/benchmark.h>

#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <cmath>

#include "common/blas_threads.h"
#include "denoise/denoise.h"
#include "motion/motion_state.h"
#include "motion/windows.h"
#include "config/dvae_config.h"
#include "bench_denoise_fixtures.h"
#include "smpl/body_model.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

using bench::NoisyWalkObservation;
using bench::RandomDenoiser;

const BodyModel& Body() { return bench::OpenBody(); }

const char* kConfigs[] = {"cpu", "paper"};

// Matmul FLOPs (2 per multiply-add) of one denoiser window of T+1 frames in regression mode:
// q_omega's LSTM over T+1 frames and its head, the encoder's data LSTM over T frames, e_ini,
// T posterior MLPs and T-1 latent LSTM steps, d_ini (twice: Decode and h_0), T decoder steps,
// d_x and d_z over T frames, the noise MLP over T+1 frames. Body joints and fusion excluded.
double NetworkFlopsPerWindow(const DvaeConfig& c, int64_t T) {
  const double D = c.state_dim, Z = c.latent_dim, H = c.lstm_hidden, M = c.mlp_hidden, O = 66;
  const auto lstm = [&](double in) { return 2.0 * 4.0 * H * (in + H); };
  const auto mlp = [&](double in, double out) { return 2.0 * (in * M + M * M + M * out); };
  return (T + 1) * lstm(D) + mlp(H, 2 * D)               // q_omega
         + T * lstm(D) + mlp(D, 2 * H)                    // encoder data LSTM, e_ini
         + T * mlp(2 * H, 2 * Z) + (T - 1) * lstm(Z)      // posterior, latent LSTM
         + 2 * mlp(D, 2 * H) + T * lstm(Z)                // d_ini x2, decoder LSTM
         + T * mlp(H, D) + T * mlp(H, 2 * Z)              // d_x, d_z
         + (T + 1) * mlp(H + 2 * O, 2 * O);               // e_b
}

int64_t WindowsOf(int64_t frames, int64_t T, int64_t stride) {
  WindowOptions o;
  o.frames = std::min<int64_t>(T, frames - 1);
  o.stride = stride;
  o.cover_end = true;
  return static_cast<int64_t>(WindowStarts(frames, o).size());
}

// args: config index, clips, stride, IK refinement iterations, intra-op threads, BLAS threads,
// workers (DenoiseOptions::workers: groups of clips on threads of their own).
void BM_DenoiseBatched(benchmark::State& state) {
  const std::string config = kConfigs[state.range(0)];
  const int previous = at::get_num_threads();
  at::set_num_threads(static_cast<int>(state.range(4)));
  SetBlasThreads(static_cast<int>(state.range(5)));
  const int64_t clips = state.range(1), frames = 300, stride = state.range(2);
  MotionDenoiser model = RandomDenoiser(config);
  std::vector<Observation> obs;
  std::vector<std::string> names;
  for (int64_t k = 0; k < clips; ++k) {
    obs.push_back(NoisyWalkObservation(frames, 0.37 * k));
    names.push_back("bench" + std::to_string(k));
  }
  DenoiseOptions options;
  options.stride = stride;
  options.ik.iterations = static_cast<int>(state.range(3));
  options.workers = state.range(6);
  for (auto _ : state) benchmark::DoNotOptimize(Denoise(model, Body(), obs, names, options));
  const DvaeConfig& c = model->dvae()->config();
  const double windows = static_cast<double>(clips * WindowsOf(frames, c.window, stride));
  state.SetItemsProcessed(state.iterations() * clips * frames);
  state.counters["net_GFLOPs"] = benchmark::Counter(windows * NetworkFlopsPerWindow(c, c.window) * 1e-9,
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = at::get_num_threads();
  at::set_num_threads(previous);
  SetBlasThreads(previous);
}

// args: config index, intra-op threads, IK refinement iterations, BLAS threads, network
// threads (DenoiseOptions::network_threads: each layer split over a ThreadTeam).
void BM_DenoiseOneClip(benchmark::State& state) {
  const std::string config = kConfigs[state.range(0)];
  const int previous = at::get_num_threads();
  at::set_num_threads(static_cast<int>(state.range(1)));
  SetBlasThreads(static_cast<int>(state.range(3)));
  MotionDenoiser model = RandomDenoiser(config);
  const Observation obs = NoisyWalkObservation(30, 0.0);
  DenoiseOptions options;
  options.ik.iterations = static_cast<int>(state.range(2));
  options.network_threads = static_cast<int>(state.range(4));
  for (auto _ : state) benchmark::DoNotOptimize(Denoise(model, Body(), obs, "bench", options));
  const DvaeConfig& c = model->dvae()->config();
  state.SetItemsProcessed(state.iterations() * 30);
  state.counters["net_GFLOPs"] = benchmark::Counter(NetworkFlopsPerWindow(c, 29) * 1e-9,
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = at::get_num_threads();
  at::set_num_threads(previous);
  SetBlasThreads(previous);
}

// cpu: 64 clips; paper: 16 clips (a 64-clip paper pass takes ~10 s here). Strides 15 (the
// default: every frame in two windows) and 30 (= T: windows meet at one shared frame).
BENCHMARK(BM_DenoiseBatched)
    ->ArgNames({"config", "clips", "stride", "ik_iters", "threads", "blas", "workers"})
    ->Args({0, 64, 30, 0, 1, 1, 2})
    ->Args({0, 64, 30, 0, 1, 2, 1})
    ->Args({0, 64, 30, 0, 1, 1, 1})
    ->Args({0, 64, 15, 0, 1, 1, 2})
    ->Args({1, 16, 30, 0, 1, 1, 2})
    ->Args({1, 16, 30, 0, 1, 2, 1})
    ->Args({1, 16, 15, 0, 1, 1, 2})
    ->Args({0, 16, 30, 20, 1, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(BM_DenoiseOneClip)
    ->ArgNames({"config", "threads", "ik_iters", "blas", "net_threads"})
    ->Args({0, 1, 0, 1, 1})
    ->Args({0, 1, 0, 1, 2})
    ->Args({0, 1, 0, 2, 1})
    ->Args({1, 1, 0, 1, 1})
    ->Args({1, 1, 0, 1, 2})
    ->Args({1, 1, 0, 2, 1})
    ->Args({0, 1, 20, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
