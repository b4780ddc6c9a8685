#include "runtime/result_export.h"

#include <algorithm>
#include <array>

#include "bodyfit/fit_targets.h"
#include "kernels/shape_from_joints.h"

namespace mdvae {
namespace {

constexpr double kVarianceFloorM2 = 1e-4;  // (1 cm)^2: no joint gets more than ~ m / 1e-4

std::vector<FrameParams> FramesOf(const MotionArrays& m, int64_t n) {
  std::vector<FrameParams> frames(static_cast<size_t>(n));
  for (int64_t f = 0; f < n; ++f) {
    std::copy_n(m.root_orient.data() + 3 * f, 3, frames[f].begin());
    std::copy_n(m.pose_body.data() + 63 * f, 63, frames[f].begin() + 3);
    std::copy_n(m.trans.data() + 3 * f, 3, frames[f].begin() + kPoseParams);
  }
  return frames;
}

double VarianceMean(const std::vector<double>& variance) {
  double mean = 0;
  for (double v : variance) mean += v + kVarianceFloorM2;
  return mean / static_cast<double>(std::max<size_t>(1, variance.size()));
}

std::vector<double> VarianceWeights(const std::vector<double>& variance, double mean) {
  std::vector<double> w(variance.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = mean / (variance[i] + kVarianceFloorM2);
  return w;
}

}  // namespace

void ExportFitOptions::Validate(const std::string& where) const { fit.Validate(where); }

void ExportResultArrays(const RestJointBasis& basis, const BodySkeleton& skeleton, const ExportFitOptions& options,
                        ResultArrays* r, BodyJointFitSummary* summary, ExportContinuation* continuation) {
  if (r->decoded_motion.empty()) r->decoded_motion = r->motion;
  const MotionArrays& decoded = r->decoded_motion;
  const int64_t n = static_cast<int64_t>(decoded.root_orient.size() / 3);
  const bool carried = continuation != nullptr && continuation->started;
  MotionArrays written = decoded;
  if (carried) {
    if (options.enabled && options.betas_from_fused_joints) written.betas = continuation->betas;
  } else if (options.enabled && options.betas_from_fused_joints && r->frames > 0) {
    const std::vector<char> all(static_cast<size_t>(r->frames * 22), 1);
    written.betas = FitBetasToBoneLengthsFrames(basis, r->joints.data(), reinterpret_cast<const bool*>(all.data()),
                                                r->frames);
  }
  std::array<double, kFitBetas> betas{};
  for (size_t i = 0; i < std::min<size_t>(kFitBetas, written.betas.size()); ++i) betas[i] = written.betas[i];
  const bool weighted = options.noise_variance_weights && !r->noise_variance.empty();
  const double variance_mean = carried ? continuation->variance_mean : VarianceMean(r->noise_variance);
  std::vector<FrameParams> frames = FramesOf(decoded, n);
  BodyJointFitSummary s;
  if (options.enabled && n > 0) {
    std::vector<double> weights = weighted ? VarianceWeights(r->noise_variance, variance_mean) : std::vector<double>{};
    if (!carried) {
      frames = FitBodyToJoints(skeleton, betas.data(), r->joints, weights, frames, r->fps, options.fit, &s);
    } else {
      // The previous piece's last frame ahead of this piece's, then dropped.
      std::vector<double> targets = continuation->last_joints;
      targets.insert(targets.end(), r->joints.begin(), r->joints.end());
      if (weighted) {
        std::vector<double> w = VarianceWeights(continuation->last_variance, variance_mean);
        w.insert(w.end(), weights.begin(), weights.end());
        weights = std::move(w);
      }
      frames.insert(frames.begin(), continuation->last_written);
      frames = FitBodyToJoints(skeleton, betas.data(), targets, weights, frames, r->fps, options.fit, &s);
      frames.erase(frames.begin());
      s.frames = n;
    }
  }
  written.root_orient.assign(static_cast<size_t>(n * 3), 0.0);
  written.pose_body.assign(static_cast<size_t>(n * 63), 0.0);
  written.trans.assign(static_cast<size_t>(n * 3), 0.0);
  r->motion_joints.assign(static_cast<size_t>(n * kFitJoints * 3), 0.0);
  for (int64_t f = 0; f < n; ++f) {
    std::copy_n(frames[f].begin(), 3, written.root_orient.data() + 3 * f);
    std::copy_n(frames[f].begin() + 3, 63, written.pose_body.data() + 63 * f);
    std::copy_n(frames[f].begin() + kPoseParams, 3, written.trans.data() + 3 * f);
    const auto j = FrameJoints(skeleton, betas.data(), frames[f]);
    std::copy(j.begin(), j.end(), r->motion_joints.data() + f * kFitJoints * 3);
  }
  if (continuation != nullptr && n > 0) {
    if (!carried) {
      continuation->betas = written.betas;
      continuation->variance_mean = variance_mean;
      continuation->started = true;
    }
    const auto last = static_cast<size_t>(n - 1);
    continuation->last_joints.assign(r->joints.begin() + static_cast<std::ptrdiff_t>(last * kFitJoints * 3),
                                     r->joints.begin() + static_cast<std::ptrdiff_t>((last + 1) * kFitJoints * 3));
    continuation->last_variance.clear();
    if (!r->noise_variance.empty()) {
      continuation->last_variance.assign(r->noise_variance.begin() + static_cast<std::ptrdiff_t>(last * kFitJoints),
                                         r->noise_variance.end());
    }
    continuation->last_written = frames[last];
  }
  r->motion = std::move(written);
  if (summary) *summary = s;
}

}  // namespace mdvae
