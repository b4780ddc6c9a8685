// mdvae-denoise: `mdvae denoise --mode regression` for joint observations in a process that
// never loads LibTorch (src/runtime/, LibTorch-free modules only; docs/denoising.md
// "Runtime"). Same flags, same output files and the same messages as the mdvae command; the
// outputs equal it to 1e-5 (tests/runtime/runtime_equivalence_test.cc). Why a program of its
// own rather than lazy loading inside mdvae: the mdvae program links LibTorch, and the dynamic
// linker maps its 296 libraries before main runs (about a second here), so no choice made in
// main can avoid that; a second program linked without LibTorch starts in milliseconds.
// What needs LibTorch is refused with a line that says which command does it: the optimize
// and finetune-clip modes, models of SMPL-parameter observations, and BVH on a studio's rig
// (`--rig`; `mdvae export-bvh OUT.npz --rig TAKE.bvh -o OUT.bvh` converts the result). `--bvh`
// on the body's own skeleton is written here (bodyfit/body_bvh.h). A clip longer than
// --segment_seconds is read, denoised and written a segment at a time, as mdvae does
// (runtime/runtime_denoise.h RuntimeDenoiseInPieces), so memory does not grow with it.
//
// usage: mdvae-denoise --model MODEL_DIR IN.npz... -o OUT [--flags of mdvae denoise]
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bodyfit/body_bvh.h"
#include "bvh/bvh_writer.h"
#include "common/atomic_file.h"
#include "common/blas_threads.h"
#include "common/error.h"
#include "common/heap_pages.h"
#include "config/inference_options.h"
#include "export_fit_flags.h"
#include "inference_flags.h"
#include "io/npz.h"
#include "npz_inputs.h"
#include "runtime/result_parts_writer.h"
#include "runtime/runtime_denoise.h"

// The flags of `mdvae denoise` (apps/mdvae/denoise_command.cc, common_flags.cc), so that a
// command line for one runs the other. Those of other modes are accepted and checked against
// the mode, as mdvae does.
DEFINE_string(o, "", "Output file (or folder, where the command says so)");
DEFINE_string(body, "", "SMPL-family body model .npz (default: data/body/neutral.npz or $MDVAE_BODY)");
DEFINE_string(model, "", "Trained model folder");
DEFINE_int32(seed, 0, "Random seed (unused by regression)");
DEFINE_int32(threads, 0, "OpenBLAS threads (0: OpenBLAS's default)");
DEFINE_bool(progress, true, "Unused (regression shows no progress bar)");
DEFINE_string(mode, "regression", "denoise: only 'regression' runs here (the other modes need mdvae denoise)");
DEFINE_int32(denoise_stride, 15, "denoise: frames between window starts (overlaps are cross-faded)");
DEFINE_int32(regression_workers, 0, "denoise: accepted for mdvae's command lines; the runtime runs one pipeline");
DEFINE_int32(network_threads, 1, "denoise of ONE file: threads each forward pass is split over");
DEFINE_string(bvh, "", "denoise: also write the motion as BVH on the body's skeleton (a file, or a folder for "
                       "several inputs)");
DEFINE_double(segment_seconds, 300,
              "denoise: joint observations longer than this many seconds are read and denoised in segments of "
              "this length (plus --segment_margin_seconds of context each side), each segment written to the "
              "output as it is done, so that memory does not grow with the clip (0: every clip whole)");
DEFINE_double(segment_margin_seconds, 4, "denoise: context denoised on each side of a segment and dropped");
DEFINE_string(rig, "", "refused here: BVH on a studio's rig needs mdvae (mdvae export-bvh OUT.npz --rig TAKE.bvh)");

namespace mdvae {
namespace {

constexpr size_t kFilesPerBatch = 64;  // as mdvae denoise: windows of 64 files share passes

std::string BodyPath() {
  std::string path = FLAGS_body;
  if (path.empty()) {
    const char* env = std::getenv("MDVAE_BODY");
    path = env != nullptr && *env ? env : std::string(MDVAE_SOURCE_DIR) + "/data/body/neutral.npz";
  }
  if (!std::filesystem::exists(path)) throw Error(path, "body model not found (run `mdvae make-body` or pass --body)");
  return path;
}

RuntimeDenoiseOptions OptionsFromFlags() {
  if (FLAGS_mode != "regression") {
    if (FLAGS_mode == "optimize" || FLAGS_mode == "finetune-clip") {
      throw MakeError("--mode", "'", FLAGS_mode, "' needs LibTorch; run it with mdvae denoise --mode ", FLAGS_mode);
    }
    throw MakeError("--mode", "unknown mode '", FLAGS_mode, "' (regression, optimize, finetune-clip)");
  }
  if (!FLAGS_rig.empty()) {
    throw Error("--rig", "BVH on a studio's rig needs LibTorch; run mdvae export-bvh OUT.npz --rig " + FLAGS_rig +
                             " -o OUT.bvh, or mdvae denoise --bvh --rig");
  }
  if (FLAGS_denoise_stride < 1) throw MakeError("--denoise_stride", "must be >= 1, got ", FLAGS_denoise_stride);
  if (FLAGS_network_threads < 1) throw MakeError("--network_threads", "must be >= 1, got ", FLAGS_network_threads);
  if (FLAGS_regression_workers < 0) throw Error("--regression_workers", "must be >= 0");
  if (!(FLAGS_segment_seconds >= 0)) throw MakeError("--segment_seconds", "must be >= 0, got ", FLAGS_segment_seconds);
  if (!(FLAGS_segment_margin_seconds >= 0) ||
      (FLAGS_segment_seconds > 0 && FLAGS_segment_margin_seconds > FLAGS_segment_seconds)) {
    throw MakeError("--segment_margin_seconds", "must be in [0, --segment_seconds], got ",
                    FLAGS_segment_margin_seconds);
  }
  RuntimeDenoiseOptions o;
  o.segment_seconds = FLAGS_segment_seconds;
  o.segment_margin_seconds = FLAGS_segment_margin_seconds;
  o.stride = FLAGS_denoise_stride;
  o.network_threads = FLAGS_network_threads;
  o.export_fit = app::ExportFitOptionsFromFlags();
  return o;
}

InferenceOptions InferenceFromFlags(const RuntimeModel& model) {
  return WithInferenceOverrides(InferenceOptionsOf(model.config), app::InferenceOverridesFromFlags());
}

// One input's denoised result: whole in memory, or (a clip longer than a segment) already in
// its output's temporaries, with the written motion kept for --bvh.
struct DenoisedFile {
  std::string output;
  int64_t frames = 0;
  double fps = 0;
  double runtime_s = 0;
  BodyJointFitSummary fit;
  ResultArrays result;                         // whole
  std::unique_ptr<ResultPartsWriter> streamed;  // in segments
  int64_t segments = 1;
  MotionArrays streamed_motion;                // in segments, with --bvh

  const MotionArrays& motion() const { return streamed ? streamed_motion : result.motion; }
};

// One observation longer than a segment, read a segment at a time and its pieces appended to
// the output's temporaries as they come; with --bvh their written motion is kept (the one
// part of the result that grows with the clip, under 1 KB a frame).
DenoisedFile DenoiseFileInPieces(const RuntimeModel& model, const BodyArrays& body, const ObservationRows& source,
                             const std::string& output, bool to_folder, const RuntimeDenoiseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  DenoisedFile f;
  f.output = output;
  f.fps = source.fps();
  f.segments = RuntimeSegmentCount(source, options);
  f.streamed = std::make_unique<ResultPartsWriter>(output);
  // The temporaries go beside the output: an output folder is made now, not after denoising
  // (a killed earlier run's are cleared once, by CreateOutputFolder after all files are done).
  if (to_folder) std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  RuntimeDenoiseInPieces(model, body, source, options,
                         [&](ResultArrays&& piece) {
                           ReleaseFreeHeap();  // the segment's working set, freed before its piece came
                           f.streamed->Append(ResultArraysNpz(piece, output), piece.frames);
                           if (FLAGS_bvh.empty()) return;
                           MotionArrays& m = f.streamed_motion;
                           const auto append = [](std::vector<double>& to, const std::vector<double>& from) {
                             to.insert(to.end(), from.begin(), from.end());
                           };
                           append(m.root_orient, piece.motion.root_orient);
                           append(m.pose_body, piece.motion.pose_body);
                           append(m.trans, piece.motion.trans);
                           if (m.betas.empty()) m.betas = piece.motion.betas;
                         },
                         &f.fit);
  f.frames = f.streamed->frames();
  f.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

// Files [first, first + count): those longer than a segment one by one in pieces (each timed
// alone), the others in one RuntimeDenoise call (their windows share forward passes), each
// one's runtime_s its share (by frames) of that call's wall time.
std::vector<DenoisedFile> DenoiseFiles(const RuntimeModel& model, const BodyArrays& body, const app::NpzInputs& in,
                                       const std::string& out, size_t first, size_t count,
                                       const RuntimeDenoiseOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<DenoisedFile> files;
  std::vector<std::string> names;
  std::vector<ObservationArrays> observations;
  double streamed_seconds = 0;
  for (size_t k = first; k < first + count; ++k) {
    const std::string& name = in.files[k];
    // Its keys and sizes first: a clip longer than a segment is then read a segment at a
    // time, any other whole, from the same source (the denoiser never reads ground truth).
    const ObservationRows source = ObservationRows::Open(name);
    if (RuntimeSegmentCount(source, options) > 1) {
      files.push_back(DenoiseFileInPieces(model, body, source, in.OutputFor(name, out), in.to_folder, options));
      streamed_seconds += files.back().runtime_s;
    } else {
      names.push_back(name);
      observations.push_back(source.Frames(0, source.num_frames()));
    }
  }
  if (observations.empty()) return files;
  std::vector<BodyJointFitSummary> fits;
  std::vector<ResultArrays> denoised = RuntimeDenoise(model, body, observations, names, options, &fits);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - streamed_seconds;
  double frames = 0;
  for (const auto& o : observations) frames += static_cast<double>(o.frames);
  for (size_t k = 0; k < names.size(); ++k) {
    DenoisedFile f;
    f.output = in.OutputFor(names[k], out);
    f.frames = observations[k].frames;
    f.fps = observations[k].fps;
    f.runtime_s = seconds * static_cast<double>(f.frames) / std::max(1.0, frames);
    f.result = std::move(denoised[k]);
    f.result.runtime_s = f.runtime_s;
    f.fit = fits[k];
    files.push_back(std::move(f));
  }
  return files;
}

int Run(const std::vector<std::string>& args) {
  if (FLAGS_model.empty()) throw Error("--model", "a fine-tuned denoiser folder is required");
  if (args.empty()) throw Error("denoise", "no input file given");
  if (FLAGS_o.empty()) throw Error("denoise", "-o OUTPUT is required");
  const std::string out = FLAGS_o;
  RuntimeDenoiseOptions options = OptionsFromFlags();
  const app::NpzInputs in = app::CollectNpzInputs(args, "denoise");
  const std::vector<std::string>& inputs = in.files;
  const bool to_folder = in.to_folder;
  const RuntimeModel model = LoadRuntimeModel(FLAGS_model);
  const BodyArrays body = ReadBodyArrays(BodyPath());
  CheckRuntimeModelMatchesBody(model, body, FLAGS_model);
  options.inference = InferenceFromFlags(model);
  // One file: its small products gain nothing from OpenBLAS's own threads (as mdvae sets it).
  SetBlasThreads(inputs.size() == 1 ? 1 : (FLAGS_threads > 0 ? FLAGS_threads : 1));
  if (inputs.size() > 1) options.network_threads = 1;
  // Every input is denoised before anything is written, so a bad input leaves no output (a
  // clip longer than a segment is in its output's temporaries until then).
  std::vector<DenoisedFile> files;
  for (size_t first = 0; first < inputs.size(); first += kFilesPerBatch) {
    const size_t count = std::min(kFilesPerBatch, inputs.size() - first);
    for (DenoisedFile& f : DenoiseFiles(model, body, in, out, first, count, options)) files.push_back(std::move(f));
  }
  // BVH takes are made before anything is written too.
  std::vector<BvhClip> takes;
  if (!FLAGS_bvh.empty()) {
    const BodySkeleton skeleton = body.Skeleton();
    for (const DenoisedFile& f : files) takes.push_back(BodyPoseToBvh(f.motion(), f.fps, skeleton));
  }
  if (to_folder) app::CreateOutputFolder(out);
  if (to_folder && !takes.empty()) app::CreateOutputFolder(FLAGS_bvh);
  for (size_t k = 0; k < files.size(); ++k) {
    DenoisedFile& f = files[k];
    if (f.streamed) {
      f.streamed->Commit(f.runtime_s);
    } else {
      WriteResultArrays(f.output, f.result);
    }
    if (!takes.empty()) {
      const std::string bvh = in.BvhOutputFor(inputs[k], FLAGS_bvh);
      WriteBvh(bvh, takes[k]);
      std::cout << "denoise: " << inputs[k] << " -> " << bvh << " (BVH on the body's skeleton)\n";
    }
    if (options.export_fit.enabled) std::cout << f.fit.OneLine() << "\n";
    std::cout << "denoise: " << inputs[k] << " (" << f.frames << " frames, " << f.fps << " Hz) -> " << f.output
              << (f.streamed ? " (written in " + std::to_string(f.segments) + " segments)" : "") << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace mdvae

int main(int argc, char** argv) {
  // Reading the model and denoising touch tens of megabytes of fresh memory once: on a heap of
  // 2 MB pages that is ~500 times fewer page faults (measured: 0.24 -> 0.10 s a process here).
  mdvae::PrepareHeapForLargeReads(size_t{192} << 20);
  gflags::SetUsageMessage("mdvae-denoise --model MODEL_DIR IN.npz... -o OUT (regression mode, no LibTorch)");
  gflags::ParseCommandLineFlags(&argc, &argv, /*remove_flags=*/true);
  if (FLAGS_threads > 0) mdvae::SetBlasThreads(FLAGS_threads);
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    return mdvae::Run(args);
  } catch (const mdvae::Error& e) {
    std::cerr << "mdvae denoise: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mdvae denoise: " << e.what() << "\n";
  }
  return 1;
}
