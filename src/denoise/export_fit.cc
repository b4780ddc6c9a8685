#include "denoise/export_fit.h"

#include <algorithm>

#include "fitting/body_skeleton.h"
#include "runtime/result_export.h"
#include "smpl/body_joint_kernels.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

std::vector<double> Values(const torch::Tensor& t) {
  if (!t.defined()) return {};
  const torch::Tensor c = t.to(torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

torch::Tensor TensorOf(const std::vector<double>& v, std::vector<int64_t> shape) {
  torch::Tensor t = torch::empty(shape, torch::kFloat64);
  std::copy(v.begin(), v.end(), t.data_ptr<double>());
  return t;
}

}  // namespace

// The export itself is the runtime's (runtime/result_export.h), on the result's arrays; hands,
// gender and rate pass through from the decoded sequence.
void ExportDenoiseResult(const BodyModel& body, const ExportFitOptions& options, DenoiseResult* r,
                         BodyJointFitSummary* summary, ExportContinuation* continuation) {
  if (!r->decoded_motion.root_orient.defined()) r->decoded_motion = r->motion;
  const MotionSequence& decoded = r->decoded_motion;
  ResultArrays a;
  a.frames = r->joints.defined() ? r->joints.size(0) : 0;
  a.fps = r->fps;
  a.joints = Values(r->joints);
  a.noise_variance = Values(r->noise_variance);
  a.decoded_motion = MotionArraysOf(decoded);
  ExportResultArrays(MakeRestJointBasis(body, 22),
                     MakeBodySkeleton(body.joint_template(), body.joint_shapedirs(), body.parents()), options, &a,
                     summary, continuation);
  const int64_t n = decoded.num_frames();
  MotionSequence written = decoded;
  if (options.enabled && options.betas_from_fused_joints && a.frames > 0) {
    written.betas = TensorOf(a.motion.betas, {static_cast<int64_t>(a.motion.betas.size())});
  }
  written.root_orient = TensorOf(a.motion.root_orient, {n, 3});
  written.pose_body = TensorOf(a.motion.pose_body, {n, kPoseParams - 3});
  written.trans = TensorOf(a.motion.trans, {n, 3});
  r->motion = std::move(written);
  r->motion_joints = TensorOf(a.motion_joints, {n, kFitJoints, 3});
}

}  // namespace mdvae
