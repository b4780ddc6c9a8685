// Import speed of the BVH retargeter (target: >= 300 frames/s on 2 cores).
// Fits whole takes of the shared corpus (skipped without ../shared/data) with
// the shape and pose stages (the CLI's RealTakeFitOptions); frames_per_s counts
// the take's frames.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "bvh/bvh_reader.h"
#include "fitting/bvh_retargeter.h"
#include "smpl/open_body.h"

namespace {

std::string SharedData() {
  if (const char* env = std::getenv("MDVAE_SHARED_DIR")) return std::string(env) + "/data";
  return std::string(MDVAE_SOURCE_DIR) + "/../shared/data";
}

void BM_RetargetTake(benchmark::State& state, const std::string& relative) {
  const std::string path = SharedData() + "/" + relative;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("missing " + path).c_str());
    return;
  }
  const mdvae::BodySkeleton skeleton = mdvae::MakeBodySkeleton(mdvae::MakeOpenBody());
  const mdvae::BvhClip clip = mdvae::ReadBvh(path);
  mdvae::RetargetOptions options;
  options.fit = mdvae::RealTakeFitOptions();  // what import-bvh and build-dataset run
  options.fit.num_threads = static_cast<int>(state.range(0));
  options.fit.log_summaries = false;
  double mean = 0.0;
  for (auto _ : state) {
    const mdvae::RetargetResult r = mdvae::RetargetBvh(clip, path, skeleton, options);
    mean = r.mean_residual;
    benchmark::DoNotOptimize(r.fit_joints.data_ptr());
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(clip.num_frames()) * state.iterations(),
                         benchmark::Counter::kIsRate);
  state.counters["mean_residual_mm"] = 1000.0 * mean;
}

BENCHMARK_CAPTURE(BM_RetargetTake, bandai_walk,
                  "bandai/dataset/Bandai-Namco-Research-Motiondataset-1/data/dataset-1_walk_normal_001.bvh")
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RetargetTake, cmu_131_02, "cmu/131_02.bvh")
    ->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
