// mdvae denoise: denoises observation files with a fine-tuned denoiser. The flags become one
// DenoiseOptions (the mode and its settings, parsed and checked here, before any model is
// read); every input then goes through the library's one Denoise (denoise/denoise.h):
//   regression     one forward pass per window (seed Sec. 4);
//   optimize       per-clip Ceres fit of x0 and z under the learned prior, warm started from
//                  regression (denoise/latent_fit.h);
//   finetune-clip  a copy of the denoiser fine-tuned on the clip, then regression
//                  (denoise/internal/clip_finetune.h; the seed's optimisation mode).
// Every mode's result is written with body parameters fitted to its fused joints
// (denoise/export_fit.h; --export_fit=false writes the decoder's parameters instead).
// One input -> OUT is a file; several inputs or a folder -> OUT is a folder. optimize and
// finetune-clip also write OUT.summary.json (the solver's summary) beside each output.
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "bvh/bvh_writer.h"
#include "bvh_export.h"
#include "command.h"
#include "npz_inputs.h"
#include "common/atomic_file.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "common/heap_pages.h"
#include "common_flags.h"
#include "export_fit_flags.h"
#include "denoise/clip_segments.h"
#include "denoise/denoise.h"
#include "denoise/denoise_result_writer.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation.h"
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
DEFINE_double(segment_seconds, 300,
              "denoise: joint observations longer than this are denoised in segments of this many seconds "
              "(plus --segment_margin_seconds of context each side), each segment written to the output as "
              "it is done, so that memory does not grow with the clip's length (0: every clip whole)");
DEFINE_double(segment_margin_seconds, 4, "denoise: context denoised on each side of a segment and dropped");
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
DEFINE_double(finetune_clip_lr, 1e-4, "denoise --mode finetune-clip: Adamax learning rate");

namespace mdvae::app {
namespace {

struct DenoisedFile {
  std::string output;
  DenoiseResult result;  // a streamed file's: its written motion alone with --bvh, else nothing
  DenoiseSummary summary;
  // A clip longer than a segment: its pieces went to the output's temporaries as they were
  // done (denoise/denoise_result_writer.h); committed with the other files at the end.
  std::unique_ptr<DenoiseResultWriter> streamed;
  int64_t frames = 0;
  double fps = 0;
  double runtime_s = 0;
};

bool SmplInput(const MotionDenoiser& model) { return model->config().observation == "smpl"; }

// Regression over many joint-observation files: their windows share forward passes; the
// modes that solve clips one by one take one file per call (each file then timed alone).
constexpr size_t kRegressionFilesPerBatch = 64;

LatentFitOptions LatentFitOptionsFromFlags() {
  // Each flag checked on its own so that the error names it.
  if (FLAGS_opt_iterations < 0) throw MakeError("--opt_iterations", "must be >= 0, got ", FLAGS_opt_iterations);
  if (!(FLAGS_opt_time_budget >= 0)) {
    throw MakeError("--opt_time_budget", "must be >= 0 seconds, got ", FLAGS_opt_time_budget);
  }
  if (FLAGS_opt_lbfgs_memory < 1) throw MakeError("--opt_lbfgs_memory", "must be >= 1, got ", FLAGS_opt_lbfgs_memory);
  LatentFitOptions o;
  o.solver.line_search_direction_type = ParseLineSearchDirection(FLAGS_opt_line_search, "--opt_line_search");
  o.solver.max_num_iterations = FLAGS_opt_iterations;
  if (FLAGS_opt_time_budget > 0) o.solver.max_solver_time_in_seconds = FLAGS_opt_time_budget;
  o.solver.max_lbfgs_rank = FLAGS_opt_lbfgs_memory;
  o.solver.use_approximate_eigenvalue_bfgs_scaling = FLAGS_opt_eigenvalue_scaling;
  o.warm_start = ParseLatentWarmStart(FLAGS_opt_warm_start, "--opt_warm_start");
  o.log = false;  // the command prints the summary line itself
  return o;
}

ClipFinetuneOptions ClipFinetuneOptionsFromFlags() {
  ClipFinetuneOptions o;
  o.iterations = FLAGS_finetune_clip_iterations;
  o.learning_rate = FLAGS_finetune_clip_lr;
  o.seed = FLAGS_seed >= 0 ? static_cast<uint64_t>(FLAGS_seed) : 0;
  if (o.iterations < 0) throw MakeError("--finetune_clip_iterations", "must be >= 0, got ", o.iterations);
  if (!(o.learning_rate > 0)) throw MakeError("--finetune_clip_lr", "must be > 0, got ", o.learning_rate);
  return o;
}

// Everything but the inference settings (they start from the model's), before any model is read.
DenoiseOptions DenoiseOptionsFromFlags() {
  if (FLAGS_denoise_stride < 1) throw MakeError("--denoise_stride", "must be >= 1, got ", FLAGS_denoise_stride);
  if (FLAGS_network_threads < 1) throw MakeError("--network_threads", "must be >= 1, got ", FLAGS_network_threads);
  if (FLAGS_regression_workers < 0) throw Error("--regression_workers", "must be >= 0");
  DenoiseOptions o;
  o.mode = ParseDenoiseMode(FLAGS_mode, "--mode");
  o.stride = FLAGS_denoise_stride;
  o.network_threads = FLAGS_network_threads;
  if (!(FLAGS_segment_seconds >= 0)) throw MakeError("--segment_seconds", "must be >= 0, got ", FLAGS_segment_seconds);
  if (!(FLAGS_segment_margin_seconds >= 0) ||
      (FLAGS_segment_seconds > 0 && FLAGS_segment_margin_seconds > FLAGS_segment_seconds)) {
    throw MakeError("--segment_margin_seconds", "must be in [0, --segment_seconds], got ",
                    FLAGS_segment_margin_seconds);
  }
  o.segment_seconds = FLAGS_segment_seconds;
  o.segment_margin_seconds = FLAGS_segment_margin_seconds;
  if (o.mode == DenoiseMode::kOptimize) o.latent_fit = LatentFitOptionsFromFlags();
  if (o.mode == DenoiseMode::kFinetuneClip) o.finetune_clip = ClipFinetuneOptionsFromFlags();
  o.export_fit = ExportFitOptionsFromFlags();
  return o;
}

// The model's inference settings (denoiser.json) with the flags that override them.
InferenceOptions InferenceOptionsFromFlags(const MotionDenoiser& model) {
  return WithInferenceOverrides(InferenceOptionsOf(model->config()), app::InferenceOverridesFromFlags());
}

// Regression's threads for `count` files. The intra-op pool's threads spin beside OpenBLAS's
// and slow the BLAS-bound forward passes (bench/denoise_bench: 64 clips, 2 cores: 2,840
// frames/s with 2 + 2 threads, 10,070 with 1 intra-op thread + 2 BLAS threads), so LibTorch
// runs at one thread and --threads sizes the BLAS pools of the worker pipelines. One file is
// one pipeline: its forward passes may be split over threads (regression_network.h); its
// small products gain nothing from OpenBLAS's own threads, so BLAS stays at one there.
void SetRegressionThreads(size_t count, DenoiseOptions* options) {
  torch::set_num_threads(1);
  const int threads = FLAGS_threads > 0 ? FLAGS_threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options->workers = FLAGS_regression_workers > 0 ? FLAGS_regression_workers : threads;
  options->network_threads = count == 1 ? FLAGS_network_threads : 1;
  SetBlasThreads(count == 1 ? 1 : std::max<int>(1, threads / static_cast<int>(options->workers)));
}

// One joint observation longer than a segment, read a segment at a time and its pieces
// appended to the output's temporaries as DenoiseInPieces hands them over; with --bvh their
// written motion is kept (the one part of the result that grows with the clip, under 1 KB a
// frame).
DenoisedFile DenoiseObservationInPieces(const MotionDenoiser& model, const BodyModel& body,
                                        const ObservationSource& source, const std::string& output, bool to_folder,
                                        const DenoiseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  DenoisedFile f;
  f.output = output;
  f.fps = source.fps();
  f.streamed = std::make_unique<DenoiseResultWriter>(output);
  // The temporaries go beside the output: an output folder is made now, not after denoising
  // (a killed earlier run's are cleared once, by CreateOutputFolder after all files are done).
  if (to_folder) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  std::vector<DenoiseResult> motions;
  DenoiseInPieces(model, body, source, options,
                  [&](DenoiseResult&& piece) {
                    ReleaseFreeHeap();  // the segment's working set, freed before its piece came
                    f.streamed->Append(piece);
                    if (FLAGS_bvh.empty()) return;
                    DenoiseResult kept;
                    kept.motion = std::move(piece.motion);
                    kept.fps = piece.fps;
                    motions.push_back(std::move(kept));
                  },
                  &f.summary);
  if (!motions.empty()) f.result = ConcatDenoiseResults(motions);
  f.frames = f.streamed->frames();
  f.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

// Joint-observation files [first, first + count): those longer than a segment one by one in
// pieces (each timed alone), the others in one Denoise call, each one's runtime_s its share
// (by frames) of that call's wall time (reading, IK, networks and assembly).
std::vector<DenoisedFile> DenoiseObservationFiles(const MotionDenoiser& model, const BodyModel& body,
                                                  const NpzInputs& in_files, const std::string& out, size_t first,
                                                  size_t count, DenoiseOptions options) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::string> names;
  std::vector<Observation> observations;
  std::vector<DenoisedFile> results;
  double streamed_seconds = 0;
  if (options.mode == DenoiseMode::kRegression) SetRegressionThreads(count, &options);
  for (size_t k = first; k < first + count; ++k) {
    const std::string& in = in_files.files[k];
    // Its keys and sizes first: a clip longer than a segment is then read a segment at a
    // time, any other whole, from the same source (the denoiser never reads ground truth).
    const ObservationSource source = ObservationSource::Open(in);
    if (SegmentCount(source, options) > 1) {
      results.push_back(
          DenoiseObservationInPieces(model, body, source, in_files.OutputFor(in, out), in_files.to_folder, options));
      streamed_seconds += results.back().runtime_s;
    } else {
      names.push_back(in);
      observations.push_back(source.Frames(0, source.num_frames()));
    }
  }
  if (observations.empty()) return results;
  std::vector<DenoiseSummary> summaries;
  std::vector<DenoiseResult> denoised = Denoise(model, body, observations, names, options, &summaries);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - streamed_seconds;
  double frames = 0;
  for (const auto& o : observations) frames += static_cast<double>(o.num_frames());
  for (size_t k = 0; k < names.size(); ++k) {
    DenoisedFile f;
    f.output = in_files.OutputFor(names[k], out);
    f.frames = observations[k].num_frames();
    f.fps = observations[k].fps;
    f.runtime_s = seconds * static_cast<double>(f.frames) / std::max(1.0, frames);
    f.result = std::move(denoised[k]);
    f.result.runtime_s = f.runtime_s;
    f.summary = std::move(summaries[k]);
    results.push_back(std::move(f));
  }
  return results;
}

// One SMPL-parameter file (AMASS .npz); runtime_s is the wall time of reading and denoising it.
DenoisedFile DenoiseSequenceFile(const MotionDenoiser& model, const BodyModel& body, const std::string& in,
                                 const std::string& output, const DenoiseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // A regression pass split over network threads runs its products on those threads.
  if (options.mode == DenoiseMode::kRegression && options.network_threads > 1) SetBlasThreads(1);
  DenoisedFile f;
  f.output = output;
  f.result = Denoise(model, body, ReadAmass(in), in, options, &f.summary);
  f.frames = f.result.joints.size(0);
  f.fps = f.result.fps;
  f.runtime_s = f.result.runtime_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

}  // namespace

MDVAE_COMMAND(denoise, "denoise",
              "--model MODEL_DIR [--mode regression|optimize|finetune-clip] IN.npz... -o OUT",
              "Denoise noisy joint observations with a fine-tuned denoiser") {
  if (FLAGS_model.empty()) throw Error("--model", "a fine-tuned denoiser folder is required");
  if (args.empty()) throw Error("denoise", "no input file given");
  const std::string out = RequireOutputFlag("denoise");
  DenoiseOptions options = DenoiseOptionsFromFlags();
  const bool summary_files = options.mode != DenoiseMode::kRegression;
  const NpzInputs in_files = CollectNpzInputs(args, "denoise");
  const std::vector<std::string>& inputs = in_files.files;
  const bool to_folder = in_files.to_folder;
  if (!FLAGS_bvh.empty()) CheckBvhExportFlags("denoise");

  const MotionDenoiser model = LoadDenoiserFolder(FLAGS_model);
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  CheckModelMatchesBody(model, body, FLAGS_model);
  options.inference = InferenceOptionsFromFlags(model);
  // Every input is denoised before anything is written, so a bad input leaves no output (a
  // clip longer than a segment is in its output's temporaries until then).
  std::vector<DenoisedFile> results;
  if (summary_files) {
    for (const std::string& in : inputs) CheckNotAnInput(in_files.OutputFor(in, out) + ".summary.json", {in});
  }
  if (SmplInput(model)) {
    for (const std::string& in : inputs) {
      results.push_back(DenoiseSequenceFile(model, body, in, in_files.OutputFor(in, out), options));
      if (summary_files) std::cout << results.back().summary.OneLine() << "\n";
    }
  } else {
    const size_t per_call = options.mode == DenoiseMode::kRegression ? kRegressionFilesPerBatch : 1;
    for (size_t first = 0; first < inputs.size(); first += per_call) {
      const size_t count = std::min(per_call, inputs.size() - first);
      for (auto& r : DenoiseObservationFiles(model, body, in_files, out, first, count, options)) {
        if (summary_files) std::cout << r.summary.OneLine() << "\n";
        results.push_back(std::move(r));
      }
    }
  }
  // BVH takes are made before anything is written too (a bad --rig leaves no output).
  std::vector<BvhClip> takes;
  if (!FLAGS_bvh.empty()) {
    for (const auto& r : results) takes.push_back(SequenceToBvhFromFlags(r.result.motion, BodyPathFromFlags()));
  }
  if (to_folder) CreateOutputFolder(out);
  if (to_folder && !takes.empty()) CreateOutputFolder(FLAGS_bvh);
  for (size_t k = 0; k < results.size(); ++k) {
    DenoisedFile& f = results[k];
    if (f.streamed) {
      f.streamed->Commit(f.runtime_s);
    } else {
      WriteDenoiseResult(f.output, f.result);
    }
    if (!takes.empty()) {
      const std::string bvh = in_files.BvhOutputFor(inputs[k], FLAGS_bvh);
      WriteBvh(bvh, takes[k]);
      std::cout << "denoise: " << inputs[k] << " -> " << bvh << " (BVH on " << BvhTargetName() << ")\n";
    }
    if (summary_files) WriteFileAtomically(f.output + ".summary.json", f.summary.ToJson());
    if (options.export_fit.enabled) std::cout << f.summary.export_fit.OneLine() << "\n";
    std::cout << "denoise: " << inputs[k] << " (" << f.frames << " frames, " << f.fps << " Hz) -> " << f.output
              << (f.streamed ? " (written in " + std::to_string(f.summary.segments.size()) + " segments)" : "")
              << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
