// Training throughput of Motion-DVAE: one full optimizer step (forward with
// reparameterised sampling, DvaeLoss, backward, Adamax) at batch 64 on random
// windows, for the "cpu" and "paper" configs; for "cpu" also with the SMPL
// regulariser on the open stand-in body (joints only; joints + every 10th vertex).
// Counters: steps/s, sequences/s (wall clock) and the process's peak RSS in MiB
// (getrusage; monotonic, so run one benchmark per process for a clean figure:
// --benchmark_filter=cpu/).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "prior/adamax.h"
#include "config/dvae_config.h"
#include "prior/dvae_loss.h"
#include "prior/motion_dvae.h"
#include "prior/body_regulariser.h"
#include "prior/trainer.h"
#include "smpl/open_body.h"

namespace mdvae {
namespace {

constexpr int64_t kBatch = 64;

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// vertex_stride < 0: no regulariser; 0: joints only; k: joints + every k-th vertex.
void TrainStep(benchmark::State& state, const std::string& name, int vertex_stride) {
  const DvaeConfig c = LoadDvaeConfig(name);
  torch::manual_seed(0);
  MotionDvae model(c);
  Adamax optim(model->parameters(), AdamaxOptions(c.learning_rate));
  auto rng = at::make_generator<at::CPUGeneratorImpl>(1);
  // Centimetre-scale values like real states.
  const auto windows = torch::randn({kBatch, c.window + 1, c.state_dim}) * 10;
  DvaeLossOptions loss;
  if (vertex_stride >= 0) loss.body = MakeBodyRegulariser(MakeOpenBody(), vertex_stride);
  for (auto _ : state) {
    optim.zero_grad();
    const DvaeOutput out = model->Forward(windows, true, rng);
    const DvaeLossTerms t = DvaeLoss(out, windows, loss);
    t.total.backward();
    optim.step();
    benchmark::DoNotOptimize(t.total.item<double>());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["steps/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["seq/s"] = benchmark::Counter(n * kBatch, benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = PeakRssMiB();
}

BENCHMARK_CAPTURE(TrainStep, cpu, std::string("cpu"), -1)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);
BENCHMARK_CAPTURE(TrainStep, cpu_reg_joints, std::string("cpu"), 0)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);
BENCHMARK_CAPTURE(TrainStep, cpu_reg_vertices10, std::string("cpu"), 10)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5.0);
BENCHMARK_CAPTURE(TrainStep, paper, std::string("paper"), -1)
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
