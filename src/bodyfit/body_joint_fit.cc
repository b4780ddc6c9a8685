#include "bodyfit/body_joint_fit.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "bodyfit/internal/axis_angle.h"
#include "bodyfit/internal/bone_swing_start.h"
#include "bodyfit/internal/body_joint_fit_costs.h"
#include "bodyfit/internal/frame_levenberg_marquardt.h"
#include "bodyfit/internal/twist_continuity.h"

namespace mdvae {
namespace {

// Mean joint distance to the targets over the entries of positive weight.
double MeanJointError(const BodySkeleton& skeleton, const double* betas, const std::vector<FrameParams>& frames,
                      const std::vector<double>& targets, const std::vector<double>& sqrt_weights) {
  double sum = 0;
  int64_t count = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    const auto joints = FrameJoints(skeleton, betas, frames[f]);
    for (int j = 0; j < kFitJoints; ++j) {
      if (!(sqrt_weights[f * kFitJoints + j] > 0)) continue;
      const double* y = &targets[(f * kFitJoints + j) * 3];
      sum += std::sqrt(std::pow(joints[3 * j] - y[0], 2) + std::pow(joints[3 * j + 1] - y[1], 2) +
                       std::pow(joints[3 * j + 2] - y[2], 2));
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace

ceres::Solver::Options DefaultBodyJointFitSolverOptions() {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // Conjugate gradients on the normal equations, preconditioned by their 3x3 diagonal blocks:
  // each step costs a few products with the sparse Jacobian. Forming and factoring the normal
  // equations (SPARSE_NORMAL_CHOLESKY) costs 69^2 per data row of a frame instead.
  o.linear_solver_type = ceres::CGNR;
  o.preconditioner_type = ceres::JACOBI;
  // From the swing start (BodyJointFitOptions::swing_start) the cost is within a few per cent
  // of its minimum after two iterations. Frame by frame, one iteration and two chord steps
  // (BodyJointFitOptions::frame_chord_steps) get as close for 0.7 of the cost (on validation,
  // 0.07 mm from two iterations; docs/results/2026-12-18_export_fit_per_frame.md); the clip
  // solve (a smoothness term on) has no chord steps and wants 2 or more.
  o.max_num_iterations = 1;
  o.function_tolerance = 1e-4;
  // The step need not be exact for a trust-region method; Ceres's default cap is 500.
  o.max_linear_solver_iterations = 10;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  return o;
}

void BodyJointFitOptions::Validate(const std::string& where) const {
  for (const auto& [name, value] : {std::pair<const char*, double>{"joint_sigma_m", joint_sigma_m},
                                    {"pose_sigma_rad", pose_sigma_rad},
                                    {"rotation_acceleration_sigma", rotation_acceleration_sigma},
                                    {"translation_acceleration_sigma", translation_acceleration_sigma},
                                    {"twist_step_limit_rad", twist_step_limit_rad}}) {
    if (!(value >= 0) || !std::isfinite(value)) throw MakeError(where, name, " must be >= 0, got ", value);
  }
  if (!(joint_sigma_m > 0)) throw MakeError(where, "joint_sigma_m must be > 0, got ", joint_sigma_m);
  std::string message;
  if (!solver.IsValid(&message)) throw MakeError(where, message);
  if (frame_chord_steps < 0) throw MakeError(where, "frame_chord_steps must be >= 0, got ", frame_chord_steps);
  if (frame_smoothing_sweeps < 0) {
    throw MakeError(where, "frame_smoothing_sweeps must be >= 0, got ", frame_smoothing_sweeps);
  }
}

void BodyJointFitSummary::Add(const BodyJointFitSummary& piece) {
  const double before = static_cast<double>(frames), n = static_cast<double>(piece.frames);
  const auto mean = [&](double a, double b) { return before + n > 0 ? (a * before + b * n) / (before + n) : 0.0; };
  initial_joint_error_m = mean(initial_joint_error_m, piece.initial_joint_error_m);
  start_joint_error_m = mean(start_joint_error_m, piece.start_joint_error_m);
  final_joint_error_m = mean(final_joint_error_m, piece.final_joint_error_m);
  frames += piece.frames;
  seconds += piece.seconds;
  per_frame = per_frame || piece.per_frame;
  frame_iterations += piece.frame_iterations;
  frame_chord_steps += piece.frame_chord_steps;
  twist_resplits += piece.twist_resplits;
}

std::string BodyJointFitSummary::OneLine() const {
  std::ostringstream s;
  s.precision(3);
  s << "export fit: " << frames << " frames, joint error " << 1000 * initial_joint_error_m << " -> "
    << 1000 * start_joint_error_m << " (swing start) -> " << 1000 * final_joint_error_m << " mm, ";
  if (per_frame) {
    const double per_frame_count = static_cast<double>(std::max<int64_t>(frames, 1));
    s << static_cast<double>(frame_iterations) / per_frame_count << " iterations per frame";
    if (frame_chord_steps > 0) s << " (+" << static_cast<double>(frame_chord_steps) / per_frame_count << " chord steps)";
    if (twist_resplits > 0) s << ", " << twist_resplits << " twists re-split";
    s << ", " << seconds << " s";
    return s.str();
  }
  if (solver.iterations.empty()) {  // no solve asked for: the swing start is the result
    s << "no iterations, " << seconds << " s";
    return s.str();
  }
  s << solver.iterations.size() - 1 << " iterations, " << seconds
    << " s (Jacobians " << solver.jacobian_evaluation_time_in_seconds << " s, linear solves "
    << solver.linear_solver_time_in_seconds << " s, " << ceres::TerminationTypeToString(solver.termination_type)
    << ")";
  return s.str();
}

std::vector<FrameParams> UnwrapAxisAngles(const std::vector<FrameParams>& frames) {
  std::vector<FrameParams> out = frames;
  for (size_t f = 1; f < out.size(); ++f) {
    for (int j = 0; j < kFitJoints; ++j) WriteEquivalentNear(&out[f][3 * j], &out[f - 1][3 * j], &out[f][3 * j]);
  }
  return out;
}

namespace {

// The smoothness term's pull on frame f with its neighbours fixed: the second differences
// centred at f-1, f and f+1 that exist, |x_{f-2} - 2 x_{f-1} + x_f|^2 + 4 |x_f - (x_{f-1} +
// x_{f+1}) / 2|^2 + |x_f - 2 x_{f+1} + x_{f+2}|^2, are sum_k c_k |x_f - m_k|^2: *weight =
// sum_k c_k and *pull = sum_k c_k m_k (unnormalised), every parameter of the frame.
void SmoothnessPull(const std::vector<FrameParams>& x, size_t f, FrameParams* pull, double* weight) {
  const size_t n = x.size();
  const auto add = [&](double c, const auto& mean) {
    for (int i = 0; i < kFrameParams; ++i) (*pull)[i] += c * mean(i);
    *weight += c;
  };
  if (f >= 1 && f + 1 < n) add(4.0, [&](int i) { return 0.5 * (x[f - 1][i] + x[f + 1][i]); });
  if (f >= 2) add(1.0, [&](int i) { return 2 * x[f - 1][i] - x[f - 2][i]; });
  if (f + 2 < n) add(1.0, [&](int i) { return 2 * x[f + 1][i] - x[f + 2][i]; });
}

}  // namespace

std::vector<FrameParams> FitBodyToJoints(const BodySkeleton& skeleton, const double* betas,
                                         const std::vector<double>& targets, const std::vector<double>& weights,
                                         const std::vector<FrameParams>& start, double fps,
                                         const BodyJointFitOptions& options, BodyJointFitSummary* summary) {
  const auto began = std::chrono::steady_clock::now();
  const std::string where = "body joint fit";
  options.Validate(where);
  const size_t n = start.size();
  if (targets.size() != n * kFitJoints * 3) {
    throw MakeError(where, targets.size(), " target coordinates for ", n, " frames (expected ", n * kFitJoints * 3,
                    ")");
  }
  if (!weights.empty() && weights.size() != n * kFitJoints) {
    throw MakeError(where, weights.size(), " weights for ", n, " frames (expected ", n * kFitJoints, ")");
  }
  if (!(fps > 0)) throw MakeError(where, "frame rate must be > 0, got ", fps);

  // Non-finite targets (never observed, never filled) are left out by a zero weight; their
  // coordinates are zeroed so that no NaN reaches Ceres.
  std::vector<double> y = targets;
  std::vector<double> w_used(n * kFitJoints), sqrt_w(n * kFitJoints);
  for (size_t i = 0; i < n * kFitJoints; ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (!(w >= 0)) throw MakeError(where, "weight ", i, " is ", w, ", expected >= 0");
    const bool finite = std::isfinite(y[3 * i]) && std::isfinite(y[3 * i + 1]) && std::isfinite(y[3 * i + 2]);
    w_used[i] = finite ? w : 0.0;
    sqrt_w[i] = std::sqrt(w_used[i]) / options.joint_sigma_m;
    if (!finite) y[3 * i] = y[3 * i + 1] = y[3 * i + 2] = 0.0;
  }

  std::vector<FrameParams> prior =
      UnwrapAxisAngles(options.swing_start ? SwingBonesOntoJoints(skeleton, betas, y, w_used, start) : start);
  std::vector<FrameParams> frames = prior;
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas);
  BodyJointFitSummary s;
  s.frames = static_cast<int64_t>(n);
  s.initial_joint_error_m = MeanJointError(skeleton, betas, start, y, sqrt_w);  // a 2 pi twin turns alike
  s.start_joint_error_m = MeanJointError(skeleton, betas, frames, y, sqrt_w);

  const double inv_pose_sigma = options.pose_sigma_rad > 0 ? 1.0 / options.pose_sigma_rad : 0.0;
  const auto frame_cost = [&](size_t f) {
    return BodyJointFrameCost{&skeleton.parents, rest.data(), &y[f * kFitJoints * 3], &sqrt_w[f * kFitJoints],
                              prior[f].data(), inv_pose_sigma};
  };
  const bool temporal = options.rotation_acceleration_sigma > 0 || options.translation_acceleration_sigma > 0;
  // Accelerations in per-frame^2 units: sigma per s^2 / fps^2.
  const double frame2 = 1.0 / (fps * fps);
  const auto inverse = [frame2](double sigma) { return sigma > 0 ? 1.0 / (sigma * frame2) : 0.0; };
  const double inv_rot = inverse(options.rotation_acceleration_sigma);
  const double inv_trans = inverse(options.translation_acceleration_sigma);
  const bool sweeps = options.frame_smoothing_sweeps > 0 && options.translation_acceleration_sigma == 0;
  // No iteration allowed: the swing start is the result, and Ceres is not called (it would
  // still evaluate every frame's Jacobian once, which costs as much as a regression pass).
  if (n > 0 && options.solver.max_num_iterations > 0 && (!temporal || sweeps) && options.per_frame_solver) {
    s.per_frame = true;
    const FrameSolveOptions frame_options{options.solver.max_num_iterations, options.solver.function_tolerance,
                                          options.frame_chord_steps};
    BodyJointFrameAnalyticCost cost(frame_cost(0));
    FrameLevenbergMarquardt solver(cost);
    const auto solve = [&](size_t f, const BodyJointFrameCost& c) {
      cost.SetFrame(c);
      const FrameSolveSummary frame = solver.Solve(cost, frame_options, frames[f].data());
      s.frame_iterations += frame.iterations;
      s.frame_chord_steps += frame.chord_steps;
    };
    for (size_t f = 0; f < n; ++f) solve(f, frame_cost(f));
    const int passes = temporal ? options.frame_smoothing_sweeps : 0;
    const double w_pose = inv_pose_sigma * inv_pose_sigma;
    const double w_smooth = inv_rot * inv_rot;
    FrameParams anchor{};
    for (int pass = 0; pass < passes; ++pass) {
      for (size_t f = 0; f < n; ++f) {
        double weight = 0;
        anchor.fill(0.0);
        SmoothnessPull(frames, f, &anchor, &weight);
        if (!(weight > 0)) continue;
        BodyJointFrameCost c = frame_cost(f);
        for (int i = 0; i < kPoseParams; ++i) {
          anchor[i] = (w_pose * prior[f][i] + w_smooth * anchor[i]) / (w_pose + w_smooth * weight);
        }
        c.prior_pose = anchor.data();
        c.inv_pose_sigma = std::sqrt(w_pose + w_smooth * weight);
        solve(f, c);
      }
    }
  } else if (n > 0 && options.solver.max_num_iterations > 0) {
    ceres::Problem problem;
    std::vector<double*> blocks(kFrameBlocks);
    for (size_t f = 0; f < n; ++f) {
      for (int b = 0; b < kFrameBlocks; ++b) blocks[b] = frames[f].data() + 3 * b;
      problem.AddResidualBlock(MakeBodyJointFrameCost(frame_cost(f)), nullptr, blocks);
    }
    for (int b = 0; b < kFrameBlocks; ++b) {
      const double inv = b < kFitJoints ? inv_rot : inv_trans;
      if (!(inv > 0)) continue;
      for (size_t f = 1; f + 1 < n; ++f) {
        problem.AddResidualBlock(new BlockSecondDifferenceCost(inv), nullptr, frames[f - 1].data() + 3 * b,
                                 frames[f].data() + 3 * b, frames[f + 1].data() + 3 * b);
      }
    }
    ceres::Solve(options.solver, &problem, &s.solver);
    // An unusable solve (NaN, a failed factorisation) leaves the warm start.
    if (s.solver.termination_type == ceres::FAILURE || !std::isfinite(s.solver.final_cost)) frames = prior;
  }
  if (options.twist_step_limit_rad > 0) {
    TwistContinuitySummary twists;
    ContinueTwists(skeleton, rest, options.twist_step_limit_rad, &frames, &twists);
    s.twist_resplits = twists.resplits;
  }
  s.final_joint_error_m = MeanJointError(skeleton, betas, frames, y, sqrt_w);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  if (summary) *summary = s;
  return frames;
}

}  // namespace mdvae
