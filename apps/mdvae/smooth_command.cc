// mdvae smooth: the Gaussian temporal smoother baseline (eval/gaussian_smoother.h) on noisy
// joint observations. The output holds `joints` (so `evaluate` scores it as "fused joints"),
// `fps` and `runtime_s`.
#include <gflags/gflags.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "command.h"
#include "common/error.h"
#include "common_flags.h"
#include "denoise/observation.h"
#include "eval/gaussian_smoother.h"
#include "io_torch/npy_tensor.h"
#include "npz_inputs.h"

DEFINE_double(smooth_sigma_frames, 2.0, "smooth: Gaussian kernel sigma in frames");

namespace mdvae::app {

MDVAE_COMMAND(smooth, "smooth", "NOISY.npz... -o OUT [--smooth_sigma_frames 2]",
              "Baseline: Gaussian temporal smoothing of noisy joint observations") {
  const std::string out = RequireOutputFlag("smooth");
  const NpzInputs inputs = CollectNpzInputs(args, "smooth");
  GaussianSmootherOptions options;
  options.sigma_frames = FLAGS_smooth_sigma_frames;
  if (!(options.sigma_frames > 0)) {
    throw MakeError("--smooth_sigma_frames", "must be > 0, got ", options.sigma_frames);
  }
  // Everything is computed before anything is written: a bad input leaves no output.
  std::vector<std::pair<std::string, Npz>> results;
  for (const std::string& in : inputs.files) {
    const Observation obs = ReadObservation(in);
    const auto start = std::chrono::steady_clock::now();
    const auto joints = GaussianSmoothJoints(obs.joints, obs.mask, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Npz npz;
    npz.Set("joints", joints);
    npz.Set("fps", torch::tensor(obs.fps, torch::kFloat64));
    npz.Set("runtime_s", torch::tensor(seconds, torch::kFloat64));
    results.emplace_back(inputs.OutputFor(in, out), std::move(npz));
  }
  if (inputs.to_folder) CreateOutputFolder(out);
  for (const auto& [path, npz] : results) WriteNpz(path, npz);
  std::cout << "smooth: " << results.size() << " file(s), sigma " << options.sigma_frames
            << " frames -> " << out << "\n";
  return 0;
}

}  // namespace mdvae::app
