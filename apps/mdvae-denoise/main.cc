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
// on the body's own skeleton is written here (bodyfit/body_bvh.h).
//
// usage: mdvae-denoise --model MODEL_DIR IN.npz... -o OUT [--flags of mdvae denoise]
#include <gflags/gflags.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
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
#include "npz_inputs.h"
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
DEFINE_double(decoder_variance_cm2, 0.0, "denoise: override the model's sigma_x^2 of Eq. 11 in cm^2 (0: the model's)");
DEFINE_double(canonical_sigma_frames, -1.0, "denoise: override the model's canonical-frame smoothing (-1: the model's)");
DEFINE_double(fusion_observation_sigma_frames, -1.0, "denoise: override the temporal fusion's observation width (-1: the model's)");
DEFINE_double(fusion_decoder_sigma_frames, -1.0, "denoise: override the temporal fusion's decoder width (-1: the model's)");
DEFINE_string(mode, "regression", "denoise: only 'regression' runs here (the other modes need mdvae denoise)");
DEFINE_int32(denoise_stride, 15, "denoise: frames between window starts (overlaps are cross-faded)");
DEFINE_int32(regression_workers, 0, "denoise: accepted for mdvae's command lines; the runtime runs one pipeline");
DEFINE_int32(network_threads, 1, "denoise of ONE file: threads each forward pass is split over");
DEFINE_string(bvh, "", "denoise: also write the motion as BVH on the body's skeleton (a file, or a folder for "
                       "several inputs)");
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
  RuntimeDenoiseOptions o;
  o.stride = FLAGS_denoise_stride;
  o.network_threads = FLAGS_network_threads;
  o.export_fit = app::ExportFitOptionsFromFlags();
  return o;
}

InferenceOptions InferenceFromFlags(const RuntimeModel& model) {
  return WithInferenceOverrides(InferenceOptionsOf(model.config), FLAGS_decoder_variance_cm2, FLAGS_canonical_sigma_frames,
                                FLAGS_fusion_observation_sigma_frames, FLAGS_fusion_decoder_sigma_frames);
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
  // Every input is denoised before anything is written, so a bad input leaves no output.
  std::vector<std::string> outputs;
  std::vector<ResultArrays> results;
  std::vector<BodyJointFitSummary> fits;
  for (size_t first = 0; first < inputs.size(); first += kFilesPerBatch) {
    const size_t count = std::min(kFilesPerBatch, inputs.size() - first);
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::string> names(inputs.begin() + first, inputs.begin() + first + count);
    std::vector<ObservationArrays> observations;
    for (const std::string& in : names) observations.push_back(ReadObservationArrays(in));
    std::vector<BodyJointFitSummary> batch_fits;
    std::vector<ResultArrays> denoised = RuntimeDenoise(model, body, observations, names, options, &batch_fits);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    double frames = 0;
    for (const auto& o : observations) frames += static_cast<double>(o.frames);
    for (size_t k = 0; k < count; ++k) {
      // Each file's runtime_s is its share (by frames) of the batch's wall time.
      denoised[k].runtime_s = seconds * static_cast<double>(observations[k].frames) / std::max(1.0, frames);
      outputs.push_back(in.OutputFor(names[k], out));
      results.push_back(std::move(denoised[k]));
      fits.push_back(batch_fits[k]);
    }
  }
  // BVH takes are made before anything is written too.
  std::vector<BvhClip> takes;
  if (!FLAGS_bvh.empty()) {
    const BodySkeleton skeleton = body.Skeleton();
    for (const ResultArrays& r : results) takes.push_back(BodyPoseToBvh(r.motion, r.fps, skeleton));
  }
  if (to_folder) std::filesystem::create_directories(out);
  if (to_folder && !takes.empty()) std::filesystem::create_directories(FLAGS_bvh);
  for (size_t k = 0; k < results.size(); ++k) {
    WriteResultArrays(outputs[k], results[k]);
    if (!takes.empty()) {
      const std::string bvh = in.BvhOutputFor(inputs[k], FLAGS_bvh);
      WriteBvh(bvh, takes[k]);
      std::cout << "denoise: " << inputs[k] << " -> " << bvh << " (BVH on the body's skeleton)\n";
    }
    if (options.export_fit.enabled) std::cout << fits[k].OneLine() << "\n";
    std::cout << "denoise: " << inputs[k] << " (" << results[k].frames << " frames, " << results[k].fps << " Hz) -> "
              << outputs[k] << "\n";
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
