#include "fitting/internal/shape_fit.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Cholesky>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <thread>

#include "bodyfit/joint_fit_cost.h"

namespace mdvae {
namespace {

// Fits the pose|trans of shape frames [begin, end) alone, with the betas
// fixed (rest joints `rest`), each from its current params.
void FitFramePosesAlone(const JointFitSetup& setup, const double* rest,
                        const std::vector<std::vector<double>>& flat_targets, size_t begin,
                        size_t end, const FitOptions& options, std::vector<FrameParams>* params) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.num_threads = 1;
  solver.max_num_iterations = 2 * options.frame_max_iterations;
  solver.function_tolerance = options.frame_function_tolerance;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  for (size_t i = begin; i < end; ++i) {
    ceres::Problem problem;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PoseFrameCost, ceres::DYNAMIC, kFrameParams>(
            new PoseFrameCost{&setup, flat_targets[i].data(), rest}, setup.num_residuals()),
        nullptr, (*params)[i].data());
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
  }
}

// Warm start of the joint solve: every shape frame's pose fitted alone with
// the current betas, on up to `threads` threads. A torso-only rigid start
// leaves the limbs far from their targets; freed together with the betas they
// can settle in wrong local minima and bias the shape.
void WarmStartFramePoses(const BodySkeleton& skeleton, const JointFitSetup& setup,
                         const double* betas,
                         const std::vector<std::vector<double>>& flat_targets,
                         const FitOptions& options, std::vector<FrameParams>* params) {
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas);
  const size_t n = params->size();
  const size_t threads = std::max<size_t>(1, std::min<size_t>(options.num_threads, n));
  std::vector<std::thread> workers;
  for (size_t t = 0; t < threads; ++t) {
    const size_t begin = n * t / threads, end = n * (t + 1) / threads;
    auto run = [&, begin, end] {
      FitFramePosesAlone(setup, rest.data(), flat_targets, begin, end, options, params);
    };
    if (t + 1 == threads) {
      run();
    } else {
      workers.emplace_back(run);
    }
  }
  for (auto& w : workers) w.join();
}

}  // namespace

std::array<double, kFitBetas> LinearShapeFit(const BodySkeleton& skeleton,
                                             const FitTargets& targets,
                                             const std::vector<int>& frames,
                                             const std::vector<FrameParams>& params,
                                             const double* current_betas,
                                             const FitOptions& options) {
  using Mat3B = Eigen::Matrix<double, 3, kFitBetas>;
  using MatB = Eigen::Matrix<double, kFitBetas, kFitBetas>;
  using VecB = Eigen::Matrix<double, kFitBetas, 1>;
  const auto shapedir = [&](int j) {
    Mat3B s;
    for (int k = 0; k < 3; ++k) {
      for (int b = 0; b < kFitBetas; ++b) s(k, b) = skeleton.joint_shapedirs[(3 * j + k) * kFitBetas + b];
    }
    return s;
  };
  const auto tmpl = [&](int j) {
    return Eigen::Vector3d(skeleton.joint_template[3 * j], skeleton.joint_template[3 * j + 1],
                           skeleton.joint_template[3 * j + 2]);
  };
  const Eigen::Map<const VecB> current(current_betas);
  MatB normal = options.beta_prior_weight * MatB::Identity();
  VecB rhs = VecB::Zero();
  std::array<Mat3B, kFitJoints> a;           // d p_j / d betas
  std::array<Eigen::Vector3d, kFitJoints> c;  // p_j at betas = 0
  std::array<Eigen::Matrix3d, kFitJoints> g;  // world rotations
  for (size_t i = 0; i < frames.size(); ++i) {
    const FrameParams& p = params[i];
    for (int j = 0; j < kFitJoints; ++j) {
      Eigen::Matrix3d local;
      ceres::AngleAxisToRotationMatrix(p.data() + 3 * j, ceres::ColumnMajorAdapter3x3(local.data()));
      const int parent = skeleton.parents[j];
      if (parent < 0) {
        g[j] = local;
        a[j] = shapedir(j);
        c[j] = tmpl(j) + Eigen::Vector3d(p[kPoseParams], p[kPoseParams + 1], p[kPoseParams + 2]);
      } else {
        g[j] = g[parent] * local;
        a[j] = a[parent] + g[parent] * (shapedir(j) - shapedir(parent));
        c[j] = c[parent] + g[parent] * (tmpl(j) - tmpl(parent));
      }
    }
    const Eigen::Matrix3Xd& t = targets.frames[frames[i]];
    for (int m = 0; m < targets.num_targets(); ++m) {
      const int j = targets.body_joint[m];
      const Eigen::Vector3d r = c[j] + a[j] * current - t.col(m);
      // Huber as iteratively reweighted least squares: weight delta / |e| beyond delta.
      const double e = std::sqrt(targets.weight[m]) * r.norm();
      const double w = targets.weight[m] * (e > options.huber_delta ? options.huber_delta / e : 1.0);
      normal += w * a[j].transpose() * a[j];
      rhs += w * a[j].transpose() * (t.col(m) - c[j]);
    }
  }
  const VecB betas = normal.ldlt().solve(rhs);
  std::array<double, kFitBetas> out{};
  for (int b = 0; b < kFitBetas; ++b) out[b] = std::isfinite(betas[b]) ? betas[b] : current_betas[b];
  return out;
}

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
  const JointFitSetup setup = MakeJointFitSetup(skeleton, targets, options);
  std::vector<std::vector<double>> flat_targets;
  for (int f : result.frames) {
    const Eigen::Matrix3Xd& t = targets.frames[f];
    flat_targets.emplace_back(t.data(), t.data() + t.size());
    result.params.push_back(RigidAlignFrame(skeleton, result.betas.data(), targets, f));
  }
  WarmStartFramePoses(skeleton, setup, result.betas.data(), flat_targets, options, &result.params);
  // Alternate: betas by linear least squares for the current poses, then the
  // poses again for those betas. Each round is cheap, and the joint solve below
  // then starts next to its optimum instead of from the mean shape.
  for (int round = 0; round < options.shape_alternations; ++round) {
    result.betas = LinearShapeFit(skeleton, targets, result.frames, result.params,
                                  result.betas.data(), options);
    WarmStartFramePoses(skeleton, setup, result.betas.data(), flat_targets, options, &result.params);
  }

  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (size_t i = 0; i < result.frames.size(); ++i) {
    auto* cost = new ceres::AutoDiffCostFunction<ShapeFrameCost, ceres::DYNAMIC, kFrameParams,
                                                 kFitBetas>(
        new ShapeFrameCost{&setup, flat_targets[i].data()}, setup.num_residuals());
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
  // Started from fitted poses, the joint solve converges in a few dozen
  // iterations; real takes stall well before (RealTakeFitOptions stops them).
  solver.function_tolerance = options.frame_function_tolerance;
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
