// ReadBvh + BvhForwardKinematics: one Bandai take (data/mocap, 195 frames x
// 27 joints) and the whole ../shared/data corpus (1,168 takes, ~170k frames),
// the cost an importer or a dataset build pays.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bvh/bvh_forward_kinematics.h"
#include "bvh/bvh_reader.h"

namespace {
namespace fs = std::filesystem;

std::string SharedDataDir() {
  if (const char* env = std::getenv("MDVAE_SHARED_DIR")) return std::string(env) + "/data";
  return (fs::path(MDVAE_SOURCE_DIR).parent_path() / "shared" / "data").string();
}

void BM_ParseAndFkBandaiTake(benchmark::State& state) {
  const std::string path = std::string(MDVAE_SOURCE_DIR) + "/data/mocap/dataset-1_walk_normal_001.bvh";
  int64_t frames = 0;
  for (auto _ : state) {
    const mdvae::BvhClip clip = mdvae::ReadBvh(path);
    const auto positions = mdvae::BvhForwardKinematics(clip);
    benchmark::DoNotOptimize(positions.data());
    frames += clip.num_frames();
  }
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParseAndFkBandaiTake)->Unit(benchmark::kMillisecond);

void BM_ParseAndFkSharedCorpus(benchmark::State& state) {
  const std::string dir = SharedDataDir();
  if (!fs::is_directory(dir)) {
    state.SkipWithError(("../shared/data not found at " + dir + " (set MDVAE_SHARED_DIR); skipped").c_str());
    return;
  }
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".bvh") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  using Clock = std::chrono::steady_clock;
  double parse_s = 0, fk_s = 0;
  int64_t frames = 0;
  for (auto _ : state) {
    for (const std::string& path : files) {
      const auto t0 = Clock::now();
      const mdvae::BvhClip clip = mdvae::ReadBvh(path);
      const auto t1 = Clock::now();
      const auto positions = mdvae::BvhForwardKinematics(clip);
      benchmark::DoNotOptimize(positions.data());
      fk_s += std::chrono::duration<double>(Clock::now() - t1).count();
      parse_s += std::chrono::duration<double>(t1 - t0).count();
      frames += clip.num_frames();
    }
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["files"] = static_cast<double>(files.size());
  state.counters["frames"] = static_cast<double>(frames) / n;
  state.counters["parse_s"] = parse_s / n;
  state.counters["fk_s"] = fk_s / n;
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
// Seconds per pass over the corpus = the reported time.
BENCHMARK(BM_ParseAndFkSharedCorpus)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
