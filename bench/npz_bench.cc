// ReadNpz / WriteNpz of a ~1 MB (uncompressed) archive, stored and deflated:
// the cost of loading one AMASS-sized sequence.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "io_torch/npy_tensor.h"

namespace {

std::string MakeArchive(bool compress) {
  // 800 frames x 156 poses of smooth motion-like values (~1 MB of doubles).
  const torch::Tensor t = torch::arange(800 * 156, torch::kDouble).reshape({800, 156});
  mdvae::Npz npz;
  npz.Set("poses", torch::sin(t * 0.001) + torch::cos(t * 0.37));
  npz.Set("trans", torch::rand({800, 3}, torch::kDouble));
  npz.Set("gender", mdvae::NpyArray::FromString("female"));
  const std::string path = "/tmp/mdvae_npz_bench_" + std::to_string(::getpid()) + (compress ? "_z" : "_s") + ".npz";
  mdvae::WriteNpz(path, npz, compress);
  return path;
}

void BM_ReadNpz(benchmark::State& state) {
  const std::string path = MakeArchive(state.range(0) != 0);
  for (auto _ : state) {
    mdvae::Npz npz = mdvae::ReadNpz(path);
    benchmark::DoNotOptimize(npz.Get("poses").data.data());
  }
  state.SetBytesProcessed(state.iterations() * int64_t{800} * 159 * 8);
  std::remove(path.c_str());
}
BENCHMARK(BM_ReadNpz)->Arg(1)->Arg(0)->ArgName("deflated")->Unit(benchmark::kMillisecond);

void BM_WriteNpz(benchmark::State& state) {
  const std::string source = MakeArchive(false);
  const mdvae::Npz npz = mdvae::ReadNpz(source);
  const std::string path = source + ".out.npz";
  for (auto _ : state) mdvae::WriteNpz(path, npz, state.range(0) != 0);
  state.SetBytesProcessed(state.iterations() * int64_t{800} * 159 * 8);
  std::remove(source.c_str());
  std::remove(path.c_str());
}
BENCHMARK(BM_WriteNpz)->Arg(1)->Arg(0)->ArgName("deflated")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
