#include "fitting/internal/pose_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "bodyfit/joint_fit_cost.h"

namespace mdvae {
namespace {

struct ChunkStats {
  std::string first_report;
  int iterations = 0;
  int frames = 0;
};

// Frames [begin, end), frame `begin` solved from each of `starts` (keeping the
// lowest cost), every later frame warm-started from the previous one. A
// shape-stage pose alone can sit in a wrong local minimum, which the warm
// starts would then carry through the whole chunk; a second, rigid start
// catches that.
void FitChunk(const JointFitSetup& setup, const double* rest, const FitTargets& targets,
              int begin, int end, const std::vector<FrameParams>& starts,
              const FitOptions& options, std::vector<FrameParams>* out, ChunkStats* stats) {
  FrameParams params = starts.front();
  std::vector<double> target(3 * targets.num_targets());
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PoseFrameCost, ceres::DYNAMIC, kFrameParams>(
          new PoseFrameCost{&setup, target.data(), rest}, setup.num_residuals()),
      nullptr, params.data());
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.num_threads = 1;
  // Consecutive frames differ little: a warm-started frame converges in a few
  // iterations, and a relative tolerance stops it once the cost stalls.
  solver.function_tolerance = options.frame_function_tolerance;
  solver.gradient_tolerance = 1e-12;
  solver.parameter_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  for (int f = begin; f < end; ++f) {
    const Eigen::Matrix3Xd& t = targets.frames[f];
    std::copy(t.data(), t.data() + t.size(), target.begin());
    solver.max_num_iterations =
        f == begin ? 2 * options.frame_max_iterations : options.warm_frame_max_iterations;
    solver.function_tolerance =
        f == begin ? options.frame_function_tolerance : options.warm_frame_function_tolerance;
    ceres::Solver::Summary summary;
    ceres::Solve(solver, &problem, &summary);
    stats->iterations += static_cast<int>(summary.iterations.size());
    if (f == begin) {
      for (size_t k = 1; k < starts.size(); ++k) {
        const FrameParams best = params;
        params = starts[k];
        ceres::Solver::Summary other;
        ceres::Solve(solver, &problem, &other);
        stats->iterations += static_cast<int>(other.iterations.size());
        if (other.final_cost < summary.final_cost) {
          summary = other;
        } else {
          params = best;
        }
      }
      stats->first_report = summary.BriefReport();
    }
    ++stats->frames;
    (*out)[f] = params;
  }
}

}  // namespace

PoseFitResult FitPoses(const BodySkeleton& skeleton, const double* betas,
                       const FitTargets& targets, const ShapeFitResult& shape,
                       const FitOptions& options) {
  const int n = targets.num_frames();
  PoseFitResult result;
  result.params.resize(n);
  if (n == 0) return result;
  const JointFitSetup setup = MakeJointFitSetup(skeleton, targets, options);
  const std::vector<double> rest = SkeletonRestJoints(skeleton, betas);

  // Chunk starts: the shape frame nearest to c * n / threads (distinct, first = 0).
  std::vector<int> starts_slot = {0};
  const int chunks = std::max(1, std::min<int>(options.num_threads, shape.frames.size()));
  for (int c = 1; c < chunks; ++c) {
    const double want = static_cast<double>(c) * n / chunks;
    int best = 0;
    for (size_t i = 0; i < shape.frames.size(); ++i) {
      if (std::abs(shape.frames[i] - want) < std::abs(shape.frames[best] - want)) best = static_cast<int>(i);
    }
    if (shape.frames[best] > shape.frames[starts_slot.back()]) starts_slot.push_back(best);
  }
  std::vector<ChunkStats> stats(starts_slot.size());
  std::vector<std::thread> workers;
  for (size_t c = 0; c < starts_slot.size(); ++c) {
    const int begin = shape.frames[starts_slot[c]];
    const int end = c + 1 < starts_slot.size() ? shape.frames[starts_slot[c + 1]] : n;
    const std::vector<FrameParams> chunk_starts = {shape.params[starts_slot[c]],
                                                   RigidAlignFrame(skeleton, betas, targets, begin)};
    auto run = [&, begin, end, c, chunk_starts] {
      FitChunk(setup, rest.data(), targets, begin, end, chunk_starts, options, &result.params,
               &stats[c]);
    };
    if (c + 1 == starts_slot.size()) {
      run();  // the last chunk on this thread
    } else {
      workers.emplace_back(run);
    }
  }
  for (auto& w : workers) w.join();
  int iterations = 0;
  for (const auto& s : stats) iterations += s.iterations;
  std::ostringstream report;
  report << stats[0].first_report << " | " << n << " frames in " << stats.size()
         << " chunks, " << iterations << " iterations";
  result.report = report.str();
  if (options.log_summaries) LOG(INFO) << "pose fit: " << result.report;
  return result;
}

}  // namespace mdvae
