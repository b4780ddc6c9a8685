// Throughput of Motion-DVAE forward and forward+backward passes (random
// weights, batch 64, windows of T+1 frames) for the "cpu" and "paper" configs.
// Counters: seq/s (items_per_second) and GFLOP/s from a multiply-add count of
// the LSTM and MLP layers (2 FLOP per multiply-add; backward counted as 2x forward).
// Rates are per wall-clock second (LibTorch runs intra-op threads).
#include <benchmark/benchmark.h>

#include <torch/torch.h>

#include "config/dvae_config.h"
#include "prior/dvae_loss.h"
#include "prior/motion_dvae.h"

namespace mdvae {
namespace {

double MlpMacs(double in, double hidden, double out) { return in * hidden + hidden * hidden + hidden * out; }
double LstmStepMacs(double in, double hidden) { return 4 * hidden * (in + hidden); }

// Multiply-adds of one window's forward pass.
double ForwardMacsPerSequence(const DvaeConfig& c) {
  const double D = c.state_dim, Z = c.latent_dim, H = c.lstm_hidden, M = c.mlp_hidden, T = c.window;
  const double encoder = MlpMacs(D, M, 2 * H) + T * LstmStepMacs(D, H) +
                         (T - 1) * LstmStepMacs(Z, H) + T * MlpMacs(2 * H, M, 2 * Z);
  const double decoder = MlpMacs(D, M, 2 * H) + T * LstmStepMacs(Z, H) + T * MlpMacs(H, M, D) +
                         T * MlpMacs(H, M, 2 * Z);
  return encoder + decoder;
}

void Run(benchmark::State& state, const std::string& name, bool backward) {
  torch::manual_seed(0);
  const DvaeConfig c = LoadDvaeConfig(name);
  MotionDvae model(c);
  const int64_t B = 64;
  const auto window = torch::randn({B, c.window + 1, c.state_dim});
  for (auto _ : state) {
    if (backward) {
      model->zero_grad();
      DvaeLoss(model->Forward(window, true), window, {}).total.backward();
    } else {
      torch::NoGradGuard g;
      benchmark::DoNotOptimize(model->Forward(window, false).mu_x.data_ptr());
    }
  }
  const double flops_per_seq = 2 * ForwardMacsPerSequence(c) * (backward ? 3 : 1);
  state.SetItemsProcessed(state.iterations() * B);
  state.counters["GFLOP/s"] = benchmark::Counter(flops_per_seq * B * state.iterations() / 1e9,
                                                 benchmark::Counter::kIsRate);
  state.counters["GFLOP/seq"] = flops_per_seq / 1e9;
}

void BM_Forward_Cpu(benchmark::State& s) { Run(s, "cpu", false); }
void BM_ForwardBackward_Cpu(benchmark::State& s) { Run(s, "cpu", true); }
void BM_Forward_Paper(benchmark::State& s) { Run(s, "paper", false); }
void BM_ForwardBackward_Paper(benchmark::State& s) { Run(s, "paper", true); }

BENCHMARK(BM_Forward_Cpu)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_ForwardBackward_Cpu)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Forward_Paper)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_ForwardBackward_Paper)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
