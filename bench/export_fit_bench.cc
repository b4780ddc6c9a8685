// What the export fit (denoise/export_fit.h) costs against the denoising it follows, on the
// committed samples with the shipped denoiser (data/models/default), one thread:
//  - BM_RegressionWithoutExportFit/<sample>: Denoise in regression mode, --export_fit=false;
//  - BM_ExportFitDefault/<sample>: ExportDenoiseResult alone on that result, default options
//    (1 Levenberg-Marquardt iteration per frame and 2 chord steps);
//  - BM_ExportFit/<sample>/<iterations>: the defaults but <iterations> per frame and no chord
//    steps (0 = the betas and the swing start);
//  - BM_ExportFitVarianceWeights/<sample>: the defaults with the noise-variance weights;
//  - BM_ExportFitChord/<sample>/<steps>: 1 iteration per frame and up to <steps> chord steps;
//  - BM_ExportFitNoTwistContinuity/<sample>: the defaults without the twist re-split.
// Counters: iterations (per frame, or Ceres's over the clip with a smoothness term), final_mm
// (mean distance of the written joints to the fused ones), resplits (twists re-split).
// The goal (issue: "must not undo the speed goals") is BM_ExportFitDefault <= 20% of the first.
#include <benchmark/benchmark.h>

#include <ATen/Parallel.h>

#include <algorithm>
#include <string>

#include "common/blas_threads.h"
#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/export_fit.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

const std::string kSource = MDVAE_SOURCE_DIR;
const char* const kSamples[] = {"dataset-1_bye_active_001_joints-gaussian", "dataset-1_bye_active_001_estimator"};

struct Shipped {
  MotionDenoiser model = LoadDenoiserFolder(kSource + "/data/models/default");
  BodyModel body = BodyModel::Load(kSource + "/data/body/neutral.npz");
};

const Shipped& Models() {
  static const Shipped shipped;
  return shipped;
}

std::string SamplePath(int64_t k) { return kSource + "/data/samples/" + kSamples[k] + ".npz"; }

DenoiseOptions RegressionOnly() {
  DenoiseOptions o;
  o.export_fit.enabled = false;
  return o;
}

void OneThread() {
  at::set_num_threads(1);
  SetBlasThreads(1);
}

void BM_RegressionWithoutExportFit(benchmark::State& state) {
  OneThread();
  const std::string path = SamplePath(state.range(0));
  const Observation obs = ReadObservation(path);
  for (auto _ : state) {
    benchmark::DoNotOptimize(Denoise(Models().model, Models().body, obs, path, RegressionOnly()));
  }
  state.SetItemsProcessed(state.iterations() * obs.num_frames());
}

// iterations, chord_steps, twist_step_limit_rad: -1 = the default.
void ExportFitCase(benchmark::State& state, bool variance_weights, int iterations, int chord_steps,
                   double twist_step_limit_rad = -1) {
  OneThread();
  const std::string path = SamplePath(state.range(0));
  const Observation obs = ReadObservation(path);
  const DenoiseResult decoded = Denoise(Models().model, Models().body, obs, path, RegressionOnly());
  ExportFitOptions options;
  options.noise_variance_weights = variance_weights;
  if (iterations >= 0) options.fit.solver.max_num_iterations = iterations;
  if (chord_steps >= 0) options.fit.frame_chord_steps = chord_steps;
  if (twist_step_limit_rad >= 0) options.fit.twist_step_limit_rad = twist_step_limit_rad;
  BodyJointFitSummary summary;
  for (auto _ : state) {
    DenoiseResult r = decoded;
    ExportDenoiseResult(Models().body, options, &r, &summary);
    benchmark::DoNotOptimize(r.motion_joints);
  }
  state.SetItemsProcessed(state.iterations() * obs.num_frames());
  state.counters["iterations"] =
      summary.per_frame ? static_cast<double>(summary.frame_iterations) / std::max<int64_t>(1, summary.frames)
                        : std::max(0.0, static_cast<double>(summary.solver.iterations.size()) - 1);
  state.counters["final_mm"] = 1000 * summary.final_joint_error_m;
  state.counters["resplits"] = static_cast<double>(summary.twist_resplits);
}

void BM_ExportFitDefault(benchmark::State& state) { ExportFitCase(state, false, -1, -1); }
void BM_ExportFit(benchmark::State& state) { ExportFitCase(state, false, static_cast<int>(state.range(1)), 0); }
void BM_ExportFitVarianceWeights(benchmark::State& state) { ExportFitCase(state, true, -1, -1); }
// 1 iteration per frame and up to N chord steps reusing its factorisation.
void BM_ExportFitChord(benchmark::State& state) { ExportFitCase(state, false, 1, static_cast<int>(state.range(1))); }
void BM_ExportFitNoTwistContinuity(benchmark::State& state) { ExportFitCase(state, false, -1, -1, 0.0); }

BENCHMARK(BM_RegressionWithoutExportFit)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExportFitDefault)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExportFit)->ArgsProduct({{0, 1}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExportFitVarianceWeights)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExportFitChord)->ArgsProduct({{0, 1}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ExportFitNoTwistContinuity)->DenseRange(0, 1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace mdvae

BENCHMARK_MAIN();
