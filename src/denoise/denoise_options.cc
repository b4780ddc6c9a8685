#include "denoise/denoise_options.h"

#include <cmath>

#include "common/error.h"
#include "runtime/segment_plan.h"

namespace mdvae {

DenoiseMode ParseDenoiseMode(const std::string& name, const std::string& where) {
  if (name == "regression") return DenoiseMode::kRegression;
  if (name == "optimize") return DenoiseMode::kOptimize;
  if (name == "finetune-clip") return DenoiseMode::kFinetuneClip;
  throw MakeError(where, "unknown mode '", name, "' (available: regression, optimize, finetune-clip)");
}

std::string DenoiseModeName(DenoiseMode mode) {
  switch (mode) {
    case DenoiseMode::kRegression: return "regression";
    case DenoiseMode::kOptimize: return "optimize";
    case DenoiseMode::kFinetuneClip: return "finetune-clip";
  }
  return "unknown";
}

LatentWarmStart ParseLatentWarmStart(const std::string& name, const std::string& where) {
  if (name == "regression") return LatentWarmStart::kRegression;
  if (name == "prior") return LatentWarmStart::kPrior;
  throw MakeError(where, "unknown warm start '", name, "' (regression or prior)");
}

std::string LatentWarmStartName(LatentWarmStart warm_start) {
  return warm_start == LatentWarmStart::kRegression ? "regression" : "prior";
}

ceres::LineSearchDirectionType ParseLineSearchDirection(const std::string& name, const std::string& where) {
  if (name == "lbfgs") return ceres::LBFGS;
  if (name == "bfgs") return ceres::BFGS;
  if (name == "steepest") return ceres::STEEPEST_DESCENT;
  throw MakeError(where, "unknown line search direction '", name, "' (lbfgs, bfgs or steepest)");
}

std::string LineSearchDirectionName(ceres::LineSearchDirectionType type) {
  switch (type) {
    case ceres::LBFGS: return "lbfgs";
    case ceres::BFGS: return "bfgs";
    case ceres::STEEPEST_DESCENT: return "steepest";
    default: break;
  }
  return ceres::LineSearchDirectionTypeToString(type);  // one the command does not offer
}

ceres::GradientProblemSolver::Options DefaultLatentFitSolverOptions() {
  ceres::GradientProblemSolver::Options o;
  o.line_search_direction_type = ceres::LBFGS;
  o.max_lbfgs_rank = 20;
  o.use_approximate_eigenvalue_bfgs_scaling = true;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-7;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

void LatentFitOptions::Validate(const std::string& where) const {
  std::string error;
  if (!solver.IsValid(&error)) throw MakeError(where, error);
}

void ClipFinetuneOptions::Validate(const std::string& where) const {
  if (iterations < 0) throw MakeError(where, "iterations must be >= 0, got ", iterations);
  if (!(learning_rate > 0)) throw MakeError(where, "learning rate must be > 0, got ", learning_rate);
}

void DenoiseOptions::Validate(const std::string& where) const {
  if (stride < 1) throw MakeError(where, "window stride must be >= 1, got ", stride);
  if (batch_size < 1) throw MakeError(where, "batch size must be >= 1, got ", batch_size);
  if (workers < 1) throw MakeError(where, "workers must be >= 1, got ", workers);
  if (network_threads < 1) throw MakeError(where, "network threads must be >= 1, got ", network_threads);
  CheckSegmentSettings(segment_seconds, segment_margin_seconds, where);
  if (inference) inference->Validate(where);
  if (mode == DenoiseMode::kOptimize) latent_fit.Validate(where);
  if (mode == DenoiseMode::kFinetuneClip) finetune_clip.Validate(where);
  if (export_fit.enabled) export_fit.Validate(where);
}

}  // namespace mdvae
