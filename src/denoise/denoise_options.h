// What `Denoise` (denoise/denoise.h) is asked to do: the mode, the settings every mode shares
// (windows, IK, inference settings, threads) once, and each mode's own settings beside them,
// as Ceres's Solver::Options holds the minimizer type and each minimizer's fields. The
// strings of the command line are parsed once, in the command; these hold enums and numbers.
#pragma once

#include <ceres/gradient_problem_solver.h>
#include <ceres/types.h>

#include <cstdint>
#include <optional>
#include <string>

#include "config/inference_options.h"
#include "denoise/joint_ik.h"
#include "bodyfit/body_joint_fit.h"
#include "runtime/export_fit_options.h"

namespace mdvae {

enum class DenoiseMode {
  kRegression,    // one forward pass of the denoiser per window (seed Sec. 4)
  kOptimize,      // per clip, Ceres fits x0 and z under the learned prior (denoise/latent_fit.h)
  kFinetuneClip,  // a copy of the denoiser fine-tuned on the clip, then regression (seed Sec. 5.2)
};

// "regression" / "optimize" / "finetune-clip"; throws "<where>: ..." otherwise.
DenoiseMode ParseDenoiseMode(const std::string& name, const std::string& where);
std::string DenoiseModeName(DenoiseMode mode);

enum class LatentWarmStart {
  kRegression,  // the denoiser's posterior means of x0 (mu_omega) and z (mu_q)
  kPrior,       // x0 = the observation's IK state, z = the prior's means rolled out from it
};

// "regression" / "prior"; throws "<where>: ..." otherwise.
LatentWarmStart ParseLatentWarmStart(const std::string& name, const std::string& where);
std::string LatentWarmStartName(LatentWarmStart warm_start);
// "lbfgs" / "bfgs" / "steepest" (the command's names for Ceres's directions); throws
// "<where>: ..." otherwise.
ceres::LineSearchDirectionType ParseLineSearchDirection(const std::string& name, const std::string& where);
std::string LineSearchDirectionName(ceres::LineSearchDirectionType type);

// The solver options the optimisation mode starts from: Ceres's defaults except L-BFGS with
// 100 iterations, a relative cost change of 1e-7 for convergence, each (L-)BFGS step started
// from gamma I, gamma = s'y / y'y (Nocedal & Wright 7.20, as PyTorch's LBFGS), and no logging
// (the summary says what happened).
ceres::GradientProblemSolver::Options DefaultLatentFitSolverOptions();

// kOptimize: the fit of all windows' x0 and z_{1:T} of a clip (denoise/latent_fit.h).
struct LatentFitOptions {
  // Passed to ceres::Solve as they are. A time budget is max_solver_time_in_seconds (per
  // clip); BFGS (dense) is refused above 8192 parameters.
  ceres::GradientProblemSolver::Options solver = DefaultLatentFitSolverOptions();
  LatentWarmStart warm_start = LatentWarmStart::kRegression;
  bool log = true;  // LOG(INFO) the summary line

  // Throws "<where>: <Ceres's message>" for options Ceres refuses.
  void Validate(const std::string& where) const;
};

// kFinetuneClip: Adamax on the clip's own windows (denoise/internal/clip_finetune.h).
struct ClipFinetuneOptions {
  int iterations = 50;          // the seed's number on AMASS (200 on i3DB)
  // 1e-4 (the dataset fine-tuning's rate is 1e-3): Adamax's first steps move every weight by
  // about the rate, and at 1e-3 they throw the tuned copy off (15 validation clips: 57 mm after
  // 10 iterations, 25.7 after 50, against 18.2 at 1e-4 and regression's 20.5; docs/denoising.md).
  double learning_rate = 1e-4;
  uint64_t seed = 0;            // reparameterisation noise

  void Validate(const std::string& where) const;
};

struct DenoiseOptions {
  DenoiseMode mode = DenoiseMode::kRegression;
  int64_t stride = 15;  // window stride (frames at 30 Hz); overlaps are cross-faded
  JointIkOptions ik;    // joint observations -> states
  // Decoder variance, canonical-frame smoothing and fusion widths. Unset: the model's own,
  // i.e. what MODEL_DIR/denoiser.json says (LoadDenoiserFolder).
  std::optional<InferenceOptions> inference;
  // Windows per forward pass: 64 keeps each pass's activations in cache (640 cpu-size windows
  // took 1.35 s in passes of 64 against 2.17 s in one pass of 640; bench/denoise_stages_bench).
  int64_t batch_size = 64;
  // Regression over many observations: they are split into this many contiguous groups of
  // about equal frame count, denoised side by side on threads of their own
  // (common/worker_threads.h). With LibTorch's intra-op pool and OpenBLAS at one thread each,
  // the groups are independent pipelines on separate cores: the dispatch-bound small ops of
  // the IK, windows and LSTM steps scale with the cores, which more BLAS threads cannot do.
  int64_t workers = 1;
  // Threads each regression forward pass is split over (denoise/internal/regression_network.h: every
  // layer's outputs divided between them, a barrier per step): what cuts one clip's latency,
  // where there is nothing to batch. Used only where one pipeline runs (workers = 1 or one
  // clip); keep OpenBLAS at one thread then (the CLI does so for a single input file).
  int network_threads = 1;
  // Joint observations longer than this many seconds are denoised in segments of this length,
  // each with segment_margin_seconds of context on both sides that is dropped afterwards
  // (denoise/clip_segments.h), so that a clip of any length runs in the working memory of one
  // segment (5 minutes: ~220 MB in regression mode). 0: every clip whole.
  double segment_seconds = 300.0;
  double segment_margin_seconds = 4.0;  // > what a kept frame reads (~2.2 s: docs/denoising.md "Long clips")
  LatentFitOptions latent_fit;         // kOptimize
  ClipFinetuneOptions finetune_clip;   // kFinetuneClip
  ExportFitOptions export_fit;         // every mode

  // The shared settings and the chosen mode's; throws "<where>: ..." (one line).
  void Validate(const std::string& where) const;
};

}  // namespace mdvae
