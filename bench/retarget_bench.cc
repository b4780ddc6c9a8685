// Import speed of the BVH retargeter (target: >= 300 frames/s on 2 cores).
// Fits whole takes committed in data/mocap/ (a Bandai walk, a CMU clip) with
// the shape and pose stages as import-bvh runs them (RealTakeFitOptions).
// Counters: frames_per_s (take frames per wall second), cpu_ms_per_frame
// (process user+sys time per frame, all threads: the figure to compare on a
// loaded machine), mean_residual_mm (accuracy kept?), and the stage split.
//   ./build/bench/retarget_bench --benchmark_min_time=3
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>

#include "bvh/bvh_reader.h"
#include "fitting/bvh_retargeter.h"
#include "smpl/open_body.h"

namespace {

double ProcessCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Solver-budget experiments without a rebuild: MDVAE_FIT_<FIELD>=value
// overrides the FitOptions field (shape_frames, shape_iterations,
// shape_alternations, warm_iterations, warm_tolerance, frame_tolerance).
void ApplyFitOverrides(mdvae::FitOptions* o) {
  const auto get = [](const char* name, double* value) {
    const char* v = std::getenv(name);
    if (v != nullptr) *value = std::atof(v);
    return v != nullptr;
  };
  double v = 0.0;
  if (get("MDVAE_FIT_SHAPE_FRAMES", &v)) o->shape_frames = static_cast<int>(v);
  if (get("MDVAE_FIT_SHAPE_ITERATIONS", &v)) o->shape_max_iterations = static_cast<int>(v);
  if (get("MDVAE_FIT_SHAPE_ALTERNATIONS", &v)) o->shape_alternations = static_cast<int>(v);
  if (get("MDVAE_FIT_WARM_ITERATIONS", &v)) o->warm_frame_max_iterations = static_cast<int>(v);
  if (get("MDVAE_FIT_WARM_TOLERANCE", &v)) o->warm_frame_function_tolerance = v;
  if (get("MDVAE_FIT_FRAME_TOLERANCE", &v)) o->frame_function_tolerance = v;
}

void BM_RetargetTake(benchmark::State& state, const std::string& relative) {
  const std::string path = std::string(MDVAE_SOURCE_DIR) + "/" + relative;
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
  ApplyFitOverrides(&options.fit);
  double mean = 0.0, shape_s = 0.0, pose_s = 0.0;
  std::string report;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    const mdvae::RetargetResult r = mdvae::RetargetBvh(clip, path, skeleton, options);
    mean = r.mean_residual;
    shape_s += r.shape_seconds;
    pose_s += r.pose_seconds;
    report = r.shape_report;
    benchmark::DoNotOptimize(r.fit_joints.data_ptr());
  }
  const double cpu = ProcessCpuSeconds() - cpu0;
  const double frames = static_cast<double>(clip.num_frames()) * state.iterations();
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1000.0 * cpu / frames;
  state.counters["mean_residual_mm"] = 1000.0 * mean;
  state.counters["shape_ms"] = 1000.0 * shape_s / state.iterations();
  state.counters["pose_ms"] = 1000.0 * pose_s / state.iterations();
  // "Iterations: 16, Initial cost: ..., Final cost: ..., Termination: ..."
  const size_t at = report.find("Iterations");
  state.SetLabel("shape: " + (at == std::string::npos ? report : report.substr(at)));
}

BENCHMARK_CAPTURE(BM_RetargetTake, bandai_walk, "data/mocap/dataset-1_walk_normal_001.bvh")
    ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RetargetTake, bandai_bow, "data/mocap/dataset-1_bow_angry_001.bvh")
    ->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RetargetTake, cmu_131_01, "data/mocap/131_01.bvh")
    ->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
