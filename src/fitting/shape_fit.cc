#include "fitting/shape_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "fitting/joint_fit_cost.h"

namespace mdvae {

std::vector<int> EvenlySpacedFrames(int num_frames, int count) {
  std::vector<int> frames;
  if (num_frames <= 0) return frames;
  if (count >= num_frames) {
    for (int i = 0; i < num_frames; ++i) frames.push_back(i);
    return frames;
  }
  if (count < 2) return {0};
  for (int k = 0; k < count; ++k) {
    const int f = static_cast<int>(std::lround(static_cast<double>(k) * (num_frames - 1) / (count - 1)));
    if (frames.empty() || frames.back() != f) frames.push_back(f);
  }
  return frames;
}

ShapeFitResult FitShape(const BodySkeleton& skeleton, const FitTargets& targets,
                        const FitOptions& options) {
  ShapeFitResult result;
  result.frames = EvenlySpacedFrames(targets.num_frames(), options.shape_frames);
  const JointFitTerms terms = MakeJointFitTerms(skeleton, targets, options);
  std::vector<std::vector<double>> flat_targets;
  for (int f : result.frames) {
    const Eigen::Matrix3Xd& t = targets.frames[f];
    flat_targets.emplace_back(t.data(), t.data() + t.size());
    result.params.push_back(RigidAlignFrame(skeleton, result.betas.data(), targets, f));
  }

  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (size_t i = 0; i < result.frames.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<ShapeFrameCost, ceres::DYNAMIC, kFrameParams,
                                                 kFitBetas>(
        new ShapeFrameCost{&terms, flat_targets[i].data()}, terms.num_residuals());
    problem.AddResidualBlock(cost, nullptr, result.params[i].data(), result.betas.data());
    ordering->AddElementToGroup(result.params[i].data(), 0);
  }
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<BetaPriorCost, kFitBetas, kFitBetas>(
          new BetaPriorCost{std::sqrt(options.beta_prior_weight)}),
      nullptr, result.betas.data());
  ordering->AddElementToGroup(result.betas.data(), 1);

  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.linear_solver_ordering.reset(ordering);
  solver.max_num_iterations = options.shape_max_iterations;
  solver.num_threads = std::max(1, options.num_threads);
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  result.report = summary.BriefReport();
  if (options.log_summaries) LOG(INFO) << "shape fit (" << result.frames.size() << " frames): " << result.report;
  return result;
}

}  // namespace mdvae
