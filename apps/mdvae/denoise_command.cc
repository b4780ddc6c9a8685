// mdvae denoise: denoises observation files with a fine-tuned denoiser. A mode dispatches
// to one function: `regression` (RegressionDenoise, one forward pass per window); the
// test-time optimisation mode (`optimize`, OptimizeDenoise) is to be added beside it.
// One input -> OUT is a file; several inputs or a folder -> OUT is a folder.
// (A --bvh export of the result would hook in after WriteDenoiseResult below.)
#include <gflags/gflags.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>

#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation.h"
#include "denoise/regression_denoise.h"
#include "smpl/body_model.h"

DEFINE_string(mode, "regression", "denoise: 'regression' (one forward pass per window)");
DEFINE_int32(denoise_stride, 15, "denoise: frames between window starts (overlaps are cross-faded)");

namespace mdvae::app {
namespace {

using DenoiseFn = std::function<DenoiseResult(MotionDenoiser&, const BodyModel&, const std::string& path)>;

DenoiseResult RegressionMode(MotionDenoiser& model, const BodyModel& body, const std::string& path) {
  DenoiseOptions options;
  options.stride = FLAGS_denoise_stride;
  if (model->config().observation == "smpl") {
    return RegressionDenoiseSequence(model, body, ReadAmass(path), path, options);
  }
  return RegressionDenoise(model, body, ReadObservation(path), path, options);
}

DenoiseFn ModeFunction(const std::string& mode) {
  if (mode == "regression") return RegressionMode;
  // "optimize": OptimizeDenoise (test-time optimisation of z), not implemented yet.
  throw MakeError("--mode", "unknown mode '", mode, "' (available: regression)");
}

std::vector<std::string> Inputs(const std::vector<std::string>& args, bool* folder_input) {
  std::vector<std::string> files;
  *folder_input = false;
  for (const std::string& a : args) {
    if (std::filesystem::is_directory(a)) {
      *folder_input = true;
      std::vector<std::string> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(a)) {
        if (e.is_regular_file() && e.path().extension() == ".npz") in_dir.push_back(e.path().string());
      }
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) throw Error(a, "folder holds no .npz file");
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      if (!std::filesystem::exists(a)) throw Error(a, "no such file");
      files.push_back(a);
    }
  }
  return files;
}

}  // namespace

MDVAE_COMMAND(denoise, "denoise", "--model MODEL_DIR [--mode regression] IN.npz... -o OUT",
              "Denoise noisy joint observations with a fine-tuned denoiser") {
  if (FLAGS_model.empty()) throw Error("--model", "a fine-tuned denoiser folder is required");
  if (args.empty()) throw Error("denoise", "no input file given");
  if (FLAGS_denoise_stride < 1) throw MakeError("--denoise_stride", "must be >= 1, got ", FLAGS_denoise_stride);
  const std::string out = RequireOutputFlag("denoise");
  const DenoiseFn run = ModeFunction(FLAGS_mode);
  bool folder_input = false;
  const std::vector<std::string> inputs = Inputs(args, &folder_input);
  const bool to_folder = folder_input || inputs.size() > 1;

  MotionDenoiser model = LoadDenoiser(FindDenoiserCheckpoint(FLAGS_model));
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  CheckModelMatchesBody(model, body, FLAGS_model);
  // Every input is denoised before anything is written, so a bad input leaves no output.
  std::vector<std::pair<std::string, DenoiseResult>> results;
  for (const std::string& in : inputs) {
    const std::string path =
        to_folder ? (std::filesystem::path(out) / std::filesystem::path(in).filename()).string() : out;
    CheckNotAnInput(path, {in});
    results.emplace_back(path, run(model, body, in));
  }
  if (to_folder) std::filesystem::create_directories(out);
  for (size_t k = 0; k < results.size(); ++k) {
    const auto& [path, r] = results[k];
    WriteDenoiseResult(path, r);  // --bvh export would hook in here (lead)
    std::cout << "denoise: " << inputs[k] << " (" << r.joints.size(0) << " frames, " << r.fps
              << " Hz) -> " << path << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
