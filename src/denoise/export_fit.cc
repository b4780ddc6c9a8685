#include "denoise/export_fit.h"

#include "denoise/shape_from_joints.h"
#include "fitting/body_skeleton.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

constexpr double kVarianceFloorM2 = 1e-4;  // (1 cm)^2: no joint gets more than ~ m / 1e-4

std::vector<FrameParams> FramesOf(const MotionSequence& seq) {
  const int64_t n = seq.num_frames();
  const torch::Tensor pose = torch::cat({seq.root_orient, seq.pose_body}, 1).to(torch::kFloat64).contiguous();
  const torch::Tensor trans = seq.trans.to(torch::kFloat64).contiguous();
  std::vector<FrameParams> frames(n);
  for (int64_t f = 0; f < n; ++f) {
    std::copy(pose.data_ptr<double>() + f * kPoseParams, pose.data_ptr<double>() + (f + 1) * kPoseParams,
              frames[f].begin());
    std::copy(trans.data_ptr<double>() + 3 * f, trans.data_ptr<double>() + 3 * (f + 1),
              frames[f].begin() + kPoseParams);
  }
  return frames;
}

std::array<double, kFitBetas> BetasOf(const MotionSequence& seq) {
  std::array<double, kFitBetas> betas{};
  if (!seq.betas.defined()) return betas;
  const torch::Tensor b = seq.betas.to(torch::kFloat64).reshape({-1}).contiguous();
  for (int64_t i = 0; i < std::min<int64_t>(kFitBetas, b.numel()); ++i) betas[i] = b.data_ptr<double>()[i];
  return betas;
}

std::vector<double> VarianceWeights(const torch::Tensor& variance) {
  const torch::Tensor v = variance.to(torch::kFloat64).contiguous() + kVarianceFloorM2;
  const torch::Tensor w = v.mean() / v;
  return std::vector<double>(w.data_ptr<double>(), w.data_ptr<double>() + w.numel());
}

}  // namespace

void ExportDenoiseResult(const BodyModel& body, const ExportFitOptions& options, DenoiseResult* r,
                         BodyJointFitSummary* summary) {
  if (!r->decoded_motion.root_orient.defined()) r->decoded_motion = r->motion;
  const MotionSequence& decoded = r->decoded_motion;
  const BodySkeleton skeleton = MakeBodySkeleton(body.joint_template(), body.joint_shapedirs(), body.parents());
  MotionSequence written = decoded;
  if (options.enabled && options.betas_from_fused_joints && r->joints.size(0) > 0) {
    const torch::Tensor all = torch::ones({r->joints.size(0), r->joints.size(1)}, torch::kBool);
    written.betas = FitBetasToBoneLengths(body, r->joints.to(torch::kFloat64), all);
  }
  const std::array<double, kFitBetas> betas = BetasOf(written);
  std::vector<FrameParams> frames = FramesOf(decoded);
  const int64_t n = static_cast<int64_t>(frames.size());
  BodyJointFitSummary s;
  if (options.enabled && n > 0) {
    const torch::Tensor joints = r->joints.to(torch::kFloat64).contiguous();
    const std::vector<double> targets(joints.data_ptr<double>(), joints.data_ptr<double>() + joints.numel());
    const std::vector<double> weights =
        options.noise_variance_weights && r->noise_variance.defined() ? VarianceWeights(r->noise_variance)
                                                                      : std::vector<double>{};
    frames = FitBodyToJoints(skeleton, betas.data(), targets, weights, frames, r->fps, options.fit, &s);
  }
  torch::Tensor pose = torch::empty({n, kPoseParams}, torch::kFloat64);
  torch::Tensor trans = torch::empty({n, 3}, torch::kFloat64);
  torch::Tensor fk = torch::empty({n, kFitJoints, 3}, torch::kFloat64);
  for (int64_t f = 0; f < n; ++f) {
    std::copy(frames[f].begin(), frames[f].begin() + kPoseParams, pose.data_ptr<double>() + f * kPoseParams);
    std::copy(frames[f].begin() + kPoseParams, frames[f].end(), trans.data_ptr<double>() + 3 * f);
    const auto j = FrameJoints(skeleton, betas.data(), frames[f]);
    std::copy(j.begin(), j.end(), fk.data_ptr<double>() + f * kFitJoints * 3);
  }
  written.root_orient = pose.narrow(1, 0, 3).contiguous();
  written.pose_body = pose.narrow(1, 3, kPoseParams - 3).contiguous();
  written.trans = trans;
  r->motion = std::move(written);
  r->motion_joints = fk;
  if (summary) *summary = s;
}

}  // namespace mdvae
