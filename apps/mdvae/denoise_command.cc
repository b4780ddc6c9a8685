// mdvae denoise: denoises observation files with a fine-tuned denoiser. A mode dispatches
// to one function:
//   regression     RegressionDenoise: one forward pass per window (seed Sec. 4);
//   optimize       OptimizeDenoise: per-clip Ceres fit of x0 and z under the learned prior,
//                  warm started from regression (fitting/latent_fit.h);
//   finetune-clip  FinetuneClipDenoise: a copy of the denoiser fine-tuned on the clip, then
//                  regression (fitting/clip_finetune.h; the seed's optimisation mode).
// One input -> OUT is a file; several inputs or a folder -> OUT is a folder. optimize and
// finetune-clip also write OUT.summary.json (the solver's summary) beside each output.
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <thread>

#include "bvh/bvh_writer.h"
#include "bvh_export.h"
#include "command.h"
#include "npz_inputs.h"
#include "common/atomic_file.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "common_flags.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation.h"
#include "denoise/regression_denoise.h"
#include "fitting/clip_finetune.h"
#include "fitting/latent_fit.h"
#include "smpl/body_model.h"

DEFINE_string(mode, "regression",
              "denoise: 'regression' (one forward pass per window), 'optimize' (Ceres fit of x0 and z per "
              "clip under the learned prior) or 'finetune-clip' (fine-tune a copy on each clip, then regression)");
DEFINE_int32(denoise_stride, 15, "denoise: frames between window starts (overlaps are cross-faded)");
DEFINE_int32(regression_workers, 0,
             "denoise --mode regression over several files: groups of files denoised side by side on this "
             "many threads, OpenBLAS at --threads / workers each (0: one per thread of --threads, or per "
             "core; 1: one pipeline with OpenBLAS at --threads)");
DEFINE_int32(network_threads, 1,
             "denoise --mode regression of ONE file: threads each forward pass is split over (every layer "
             "divided, a barrier per step; OpenBLAS at 1 thread then). Pays only on an otherwise idle "
             "machine: with another job on the cores the barriers wait for descheduled threads");
DEFINE_int32(opt_iterations, 100, "denoise --mode optimize: maximum solver iterations per clip");
DEFINE_double(opt_time_budget, 0, "denoise --mode optimize: solver wall-clock seconds per clip (0: none)");
DEFINE_string(opt_line_search, "lbfgs", "denoise --mode optimize: line search direction lbfgs|bfgs|steepest");
DEFINE_int32(opt_lbfgs_memory, 20, "denoise --mode optimize: L-BFGS memory (rank)");
DEFINE_bool(opt_eigenvalue_scaling, true,
            "denoise --mode optimize: scale each (L-)BFGS step's initial inverse Hessian by s'y/y'y "
            "(Ceres's use_approximate_eigenvalue_bfgs_scaling) instead of starting from the identity");
DEFINE_string(opt_warm_start, "regression",
              "denoise --mode optimize: start from 'regression' (the denoiser's posterior means) or 'prior'");
DEFINE_int32(finetune_clip_iterations, 50, "denoise --mode finetune-clip: Adamax iterations per clip");
DEFINE_double(finetune_clip_lr, 1e-3, "denoise --mode finetune-clip: Adamax learning rate");

namespace mdvae::app {
namespace {

struct ModeOutput {
  DenoiseResult result;
  std::string summary_json;  // empty: no summary file
  std::string summary_line;
};

using DenoiseFn = std::function<ModeOutput(MotionDenoiser&, const BodyModel&, const std::string& path)>;

bool SmplInput(const MotionDenoiser& model) { return model->config().observation == "smpl"; }

// Regression over many joint-observation files: their windows share forward passes
// (RegressionDenoiseBatch); each file's runtime_s is its share (by frames) of the batch's wall time.
constexpr size_t kRegressionFilesPerBatch = 64;

std::vector<std::pair<std::string, ModeOutput>> RegressionBatch(MotionDenoiser& model, const BodyModel& body,
                                                                const NpzInputs& in_files, const std::string& out,
                                                                size_t first, size_t count) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Observation> observations;
  std::vector<std::string> names(in_files.files.begin() + first, in_files.files.begin() + first + count);
  for (const std::string& in : names) observations.push_back(ReadObservation(in));
  DenoiseOptions options;
  options.stride = FLAGS_denoise_stride;
  if (FLAGS_regression_workers < 0) throw Error("--regression_workers", "must be >= 0");
  const int threads = FLAGS_threads > 0 ? FLAGS_threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.workers = FLAGS_regression_workers > 0 ? FLAGS_regression_workers : threads;
  // One file is one pipeline: its forward passes may be split over threads (regression_network.h).
  // Its small products gain nothing from OpenBLAS's own threads, so BLAS stays at one there.
  if (count == 1) options.network_threads = FLAGS_network_threads;
  SetBlasThreads(count == 1 ? 1 : std::max<int>(1, threads / static_cast<int>(options.workers)));
  std::vector<DenoiseResult> denoised = RegressionDenoiseBatch(model, body, observations, names, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double frames = 0;
  for (const auto& o : observations) frames += static_cast<double>(o.num_frames());
  std::vector<std::pair<std::string, ModeOutput>> results;
  for (size_t k = 0; k < count; ++k) {
    denoised[k].runtime_s = seconds * static_cast<double>(observations[k].num_frames()) / std::max(1.0, frames);
    results.emplace_back(in_files.OutputFor(names[k], out), ModeOutput{std::move(denoised[k]), "", ""});
  }
  return results;
}

ModeOutput RegressionMode(MotionDenoiser& model, const BodyModel& body, const std::string& path) {
  DenoiseOptions options;
  options.stride = FLAGS_denoise_stride;
  options.network_threads = FLAGS_network_threads;
  if (options.network_threads > 1) SetBlasThreads(1);
  if (SmplInput(model)) return {RegressionDenoiseSequence(model, body, ReadAmass(path), path, options), "", ""};
  return {RegressionDenoise(model, body, ReadObservation(path), path, options), "", ""};
}

LatentFitOptions OptimizeOptionsFromFlags() {
  LatentFitOptions o;
  o.max_iterations = FLAGS_opt_iterations;
  o.time_budget_s = FLAGS_opt_time_budget;
  o.line_search = FLAGS_opt_line_search;
  o.lbfgs_memory = FLAGS_opt_lbfgs_memory;
  o.eigenvalue_scaling = FLAGS_opt_eigenvalue_scaling;
  o.warm_start = ParseLatentWarmStart(FLAGS_opt_warm_start, "--opt_warm_start");
  o.stride = FLAGS_denoise_stride;
  o.log = false;  // the command prints the summary line itself
  // Each flag checked on its own so that the error names it.
  if (o.max_iterations < 0) throw MakeError("--opt_iterations", "must be >= 0, got ", o.max_iterations);
  if (!(o.time_budget_s >= 0)) throw MakeError("--opt_time_budget", "must be >= 0 seconds, got ", o.time_budget_s);
  ParseLineSearchDirection(o.line_search, "--opt_line_search");
  if (o.lbfgs_memory < 1) throw MakeError("--opt_lbfgs_memory", "must be >= 1, got ", o.lbfgs_memory);
  return o;
}

// A mode whose library entry points take (options, summary*) for sequences and observations.
template <typename Summary, typename FromSequence, typename FromObservation>
ModeOutput RunSummarisedMode(MotionDenoiser& model, const std::string& path, FromSequence from_sequence,
                             FromObservation from_observation) {
  Summary s;
  ModeOutput out;
  out.result = SmplInput(model) ? from_sequence(ReadAmass(path), &s) : from_observation(ReadObservation(path), &s);
  out.summary_json = s.ToJson();
  out.summary_line = s.OneLine();
  return out;
}

ModeOutput OptimizeMode(MotionDenoiser& model, const BodyModel& body, const std::string& path) {
  const LatentFitOptions options = OptimizeOptionsFromFlags();
  return RunSummarisedMode<LatentFitSummary>(
      model, path,
      [&](const MotionSequence& seq, LatentFitSummary* s) {
        return OptimizeDenoiseSequence(model, body, seq, path, options, s);
      },
      [&](const Observation& obs, LatentFitSummary* s) { return OptimizeDenoise(model, body, obs, path, options, s); });
}

ClipFinetuneOptions FinetuneClipOptionsFromFlags() {
  ClipFinetuneOptions o;
  o.iterations = FLAGS_finetune_clip_iterations;
  o.learning_rate = FLAGS_finetune_clip_lr;
  o.stride = FLAGS_denoise_stride;
  o.seed = FLAGS_seed >= 0 ? static_cast<uint64_t>(FLAGS_seed) : 0;
  if (o.iterations < 0) throw MakeError("--finetune_clip_iterations", "must be >= 0, got ", o.iterations);
  if (!(o.learning_rate > 0)) throw MakeError("--finetune_clip_lr", "must be > 0, got ", o.learning_rate);
  return o;
}

ModeOutput FinetuneClipMode(MotionDenoiser& model, const BodyModel& body, const std::string& path) {
  const ClipFinetuneOptions options = FinetuneClipOptionsFromFlags();
  return RunSummarisedMode<ClipFinetuneSummary>(
      model, path,
      [&](const MotionSequence& seq, ClipFinetuneSummary* s) {
        return FinetuneClipDenoiseSequence(model, body, seq, path, options, s);
      },
      [&](const Observation& obs, ClipFinetuneSummary* s) {
        return FinetuneClipDenoise(model, body, obs, path, options, s);
      });
}

// Also validates the chosen mode's flags, before any model is loaded.
DenoiseFn ModeFunction(const std::string& mode) {
  if (mode == "regression") return RegressionMode;
  if (mode == "optimize") {
    OptimizeOptionsFromFlags();
    return OptimizeMode;
  }
  if (mode == "finetune-clip") {
    FinetuneClipOptionsFromFlags();
    return FinetuneClipMode;
  }
  throw MakeError("--mode", "unknown mode '", mode, "' (available: regression, optimize, finetune-clip)");
}

}  // namespace

MDVAE_COMMAND(denoise, "denoise",
              "--model MODEL_DIR [--mode regression|optimize|finetune-clip] IN.npz... -o OUT",
              "Denoise noisy joint observations with a fine-tuned denoiser") {
  if (FLAGS_model.empty()) throw Error("--model", "a fine-tuned denoiser folder is required");
  if (args.empty()) throw Error("denoise", "no input file given");
  if (FLAGS_denoise_stride < 1) throw MakeError("--denoise_stride", "must be >= 1, got ", FLAGS_denoise_stride);
  if (FLAGS_network_threads < 1) throw MakeError("--network_threads", "must be >= 1, got ", FLAGS_network_threads);
  const std::string out = RequireOutputFlag("denoise");
  const DenoiseFn run = ModeFunction(FLAGS_mode);
  const NpzInputs in_files = CollectNpzInputs(args, "denoise");
  const std::vector<std::string>& inputs = in_files.files;
  const bool to_folder = in_files.to_folder;
  if (!FLAGS_bvh.empty()) CheckBvhExportFlags("denoise");

  MotionDenoiser model = LoadDenoiserFolder(FLAGS_model);
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  CheckModelMatchesBody(model, body, FLAGS_model);
  if (FLAGS_decoder_variance_cm2 != 0.0) model->SetDecoderVariance(FLAGS_decoder_variance_cm2);
  if (FLAGS_canonical_sigma_frames != -1.0) model->SetCanonicalSigmaFrames(FLAGS_canonical_sigma_frames);
  if (FLAGS_fusion_observation_sigma_frames != -1.0) {
    model->SetFusionObservationSigmaFrames(FLAGS_fusion_observation_sigma_frames);
  }
  if (FLAGS_fusion_decoder_sigma_frames != -1.0) model->SetFusionDecoderSigmaFrames(FLAGS_fusion_decoder_sigma_frames);
  // Every input is denoised before anything is written, so a bad input leaves no output.
  std::vector<std::pair<std::string, ModeOutput>> results;
  if (FLAGS_mode == "regression" && !SmplInput(model)) {
    // The intra-op pool's threads spin beside OpenBLAS's and slow the BLAS-bound forward
    // passes (bench/denoise_bench: 64 clips, 2 cores: 2,840 frames/s with 2 + 2 threads,
    // 10,070 with 1 intra-op thread + 2 BLAS threads); --threads sizes the BLAS pool.
    torch::set_num_threads(1);
    for (size_t first = 0; first < inputs.size(); first += kRegressionFilesPerBatch) {
      const size_t count = std::min(kRegressionFilesPerBatch, inputs.size() - first);
      for (auto& r : RegressionBatch(model, body, in_files, out, first, count)) results.push_back(std::move(r));
    }
  } else {
    for (const std::string& in : inputs) {
      const std::string path = in_files.OutputFor(in, out);
      CheckNotAnInput(path + ".summary.json", {in});
      const auto start = std::chrono::steady_clock::now();
      results.emplace_back(path, run(model, body, in));
      // Reading, IK, networks and assembly of this clip (not the write).
      results.back().second.result.runtime_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (!results.back().second.summary_line.empty()) std::cout << results.back().second.summary_line << "\n";
    }
  }
  // BVH takes are made before anything is written too (a bad --rig leaves no output).
  std::vector<BvhClip> takes;
  if (!FLAGS_bvh.empty()) {
    for (const auto& r : results) takes.push_back(SequenceToBvhFromFlags(r.second.result.motion, BodyPathFromFlags()));
  }
  if (to_folder) std::filesystem::create_directories(out);
  if (to_folder && !takes.empty()) std::filesystem::create_directories(FLAGS_bvh);
  for (size_t k = 0; k < results.size(); ++k) {
    const auto& [path, o] = results[k];
    WriteDenoiseResult(path, o.result);
    if (!takes.empty()) {
      const std::string bvh = to_folder ? (std::filesystem::path(FLAGS_bvh) /
                                           std::filesystem::path(inputs[k]).filename().replace_extension(".bvh"))
                                              .string()
                                        : FLAGS_bvh;
      CheckNotAnInput(bvh, {inputs[k]});
      WriteBvh(bvh, takes[k]);
      std::cout << "denoise: " << inputs[k] << " -> " << bvh << " (BVH on " << BvhTargetName() << ")\n";
    }
    if (!o.summary_json.empty()) WriteFileAtomically(path + ".summary.json", o.summary_json);
    std::cout << "denoise: " << inputs[k] << " (" << o.result.joints.size(0) << " frames, " << o.result.fps
              << " Hz) -> " << path << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
