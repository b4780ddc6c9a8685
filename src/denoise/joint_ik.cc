#include "denoise/joint_ik.h"

#include "common/error.h"
#include "denoise/internal/analytic_joint_ik.h"
#include "geometry/rotations.h"
#include "smpl/body_model.h"

namespace mdvae {

void RigidStart(const torch::Tensor& rest, const torch::Tensor& joints, const torch::Tensor& weights,
                torch::Tensor* rotation, torch::Tensor* trans) {
  const auto w = weights.unsqueeze(-1);                                    // [N,22,1]
  const auto wsum = w.sum(1, true).clamp_min(1e-12);                       // [N,1,1]
  const auto p = rest.unsqueeze(0).expand_as(joints);
  const auto p_mean = (w * p).sum(1, true) / wsum;
  const auto q_mean = (w * joints).sum(1, true) / wsum;
  const auto h = ((p - p_mean) * w).transpose(1, 2).matmul(joints - q_mean);  // [N,3,3]
  auto [u, s, vh] = torch::linalg::svd(h, false, c10::nullopt);
  const auto v = vh.transpose(1, 2);
  const auto det = torch::det(v.matmul(u.transpose(1, 2)));
  auto fix = torch::ones({joints.size(0), 3}, joints.options());
  fix.select(1, 2).copy_(det);
  const auto r = v.matmul(torch::diag_embed(fix)).matmul(u.transpose(1, 2));
  // Fewer than 3 weighted points leave the rotation undetermined: keep identity then.
  const auto enough = (weights > 0).sum(1).ge(3).view({-1, 1, 1});
  *rotation = torch::where(enough, r, torch::eye(3, joints.options()).expand_as(r));
  const auto t_rigid = q_mean.squeeze(1) - rotation->matmul(p_mean.squeeze(1).unsqueeze(-1)).squeeze(-1);
  const auto j0 = rest[0].unsqueeze(0);
  *trans = t_rigid + rotation->matmul(j0.unsqueeze(-1)).squeeze(-1) - j0;
}

namespace {

// The analytic IK of the 22 body joints for the body's rest joints at `betas` (undefined: mean).
AnalyticIkResult AnalyticBodyIk(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights,
                                const torch::Tensor& betas, bool root_only) {
  const auto zeros = torch::zeros({1, body.num_betas()}, joints.options());
  const auto rest = body.RestJoints(betas.defined() ? betas.view({1, -1}) : zeros)[0].slice(0, 0, 22);
  const std::vector<int64_t> parents(body.parents().begin(), body.parents().begin() + 22);
  return AnalyticJointIk(parents, rest, joints, weights, root_only);
}

// Betas in the body's dtype, cut to its shape count (undefined: the mean shape).
torch::Tensor BodyBetas(const BodyModel& body, const torch::Tensor& betas) {
  return betas.defined() && betas.numel() > 0
             ? betas.to(body.dtype()).reshape({-1}).slice(0, 0, std::min<int64_t>(betas.numel(), body.num_betas()))
             : torch::Tensor();
}

void CheckIkInput(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask) {
  if (joints.dim() != 3 || joints.size(1) != 22 || joints.size(2) != 3 || joints.size(0) == 0) {
    throw MakeError("joint IK", "joints must be [N,22,3] with N >= 1, got ", joints.sizes());
  }
  if (mask.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("joint IK", "mask must be [N,22], got ", mask.sizes());
  }
  if (body.num_joints() < 22) {
    throw MakeError("joint IK", "body model has ", body.num_joints(), " joints, need >= 22");
  }
}

// One chunk of frames; all tensors in the body's dtype.
void FitChunk(const BodyModel& body, const torch::Tensor& target_cm, const torch::Tensor& weights,
              const torch::Tensor& betas, const JointIkOptions& options, torch::Tensor* root_orient,
              torch::Tensor* pose_body, torch::Tensor* trans) {
  const int64_t n = target_cm.size(0);
  const int64_t num_joints = body.num_joints();
  const auto opts = target_cm.options();
  const auto beta_row = betas.defined() ? betas.view({1, -1}).expand({n, -1}) : torch::Tensor();
  const AnalyticIkResult start = AnalyticBodyIk(body, target_cm / 100.0, weights, betas, false);
  const auto r0 = start.rotations.to(opts.dtype());  // [n,22,3,3]
  if (options.iterations <= 0) {
    *root_orient = MatrixToAxisAngle(r0.select(1, 0));
    *pose_body = MatrixToAxisAngle(r0.slice(1, 1)).reshape({n, 63});
    *trans = start.trans.to(opts.dtype());
    return;
  }

  const auto identity6 = MatrixToRot6d(torch::eye(3, opts));
  // 6D parameters are optimised x kScale (as in the DVAE state) so that one unit of any
  // parameter moves the joints by about a centimetre, like trans in cm: a well-scaled
  // problem converges in far fewer LBFGS iterations.
  constexpr double kScale = 50.0;
  auto root6 = (MatrixToRot6d(r0.select(1, 0)) * kScale).detach().clone().requires_grad_(true);  // [n,6]
  auto body6 = (MatrixToRot6d(r0.slice(1, 1)) * kScale).detach().clone().requires_grad_(true);   // [n,21,6]
  auto tr = (start.trans.to(opts.dtype()) * 100.0).detach().clone().requires_grad_(true);          // cm
  const auto extra = torch::eye(3, opts).expand({n, num_joints - 22, 3, 3});

  auto loss_fn = [&]() {
    const auto rot = torch::cat(
        {Rot6dToMatrix(root6 / kScale).unsqueeze(1), Rot6dToMatrix(body6 / kScale), extra}, 1);
    const auto fk = body.ForwardRotations(rot, beta_row, tr / 100.0, false).joints.slice(1, 0, 22);
    const auto data = (weights.unsqueeze(-1) * (fk * 100.0 - target_cm).square()).sum();
    const auto prior = options.pose_prior_weight * (body6 / kScale - identity6).square().sum();
    return data + prior;
  };
  torch::AutoGradMode grad_on(true);  // callers may run under NoGradGuard
  torch::optim::LBFGS lbfgs({root6, body6, tr}, torch::optim::LBFGSOptions(1.0)
                                                    .max_iter(options.iterations)
                                                    .line_search_fn(std::string("strong_wolfe")));
  lbfgs.step([&]() {
    lbfgs.zero_grad();
    auto loss = loss_fn();
    loss.backward();
    return loss;
  });
  torch::NoGradGuard no_grad;
  *root_orient = MatrixToAxisAngle(Rot6dToMatrix(root6 / kScale));
  *pose_body = MatrixToAxisAngle(Rot6dToMatrix(body6 / kScale)).reshape({n, 63});
  *trans = tr / 100.0;
}

}  // namespace

MotionSequence FitJointsIk(const BodyModel& body, const torch::Tensor& joints,
                           const torch::Tensor& mask, const torch::Tensor& betas, double fps,
                           const JointIkOptions& options) {
  CheckIkInput(body, joints, mask);
  const auto dt = body.dtype();
  const auto b = BodyBetas(body, betas);
  std::vector<torch::Tensor> ro, pb, tr;
  for (int64_t s = 0; s < joints.size(0); s += options.chunk_frames) {
    const int64_t len = std::min<int64_t>(options.chunk_frames, joints.size(0) - s);
    torch::Tensor r, p, t;
    FitChunk(body, joints.narrow(0, s, len).to(dt) * 100.0, mask.narrow(0, s, len).to(dt), b,
             options, &r, &p, &t);
    ro.push_back(r);
    pb.push_back(p);
    tr.push_back(t);
  }
  MotionSequence seq;
  seq.root_orient = torch::cat(ro).to(torch::kFloat64).contiguous();
  seq.pose_body = torch::cat(pb).to(torch::kFloat64).contiguous();
  seq.trans = torch::cat(tr).to(torch::kFloat64).contiguous();
  seq.betas = betas.defined() ? betas.to(torch::kFloat64).reshape({-1}) : torch::zeros({0}, torch::kFloat64);
  seq.fps = fps;
  return seq;
}

RootIk FitRootIk(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& mask,
                 const torch::Tensor& betas) {
  CheckIkInput(body, joints, mask);
  const auto dt = body.dtype();
  const AnalyticIkResult r = AnalyticBodyIk(body, joints.to(dt), mask.to(dt), BodyBetas(body, betas), true);
  return {r.rotations.select(1, 0).contiguous(), r.trans};
}

}  // namespace mdvae
