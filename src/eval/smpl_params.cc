#include "eval/smpl_params.h"

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "smpl/body_model.h"
#include "kernels/joint_names.h"

namespace mdvae {

SmplParams ParamsFromSequence(const MotionSequence& seq) {
  const int64_t n = seq.num_frames();
  torch::Tensor hands = seq.has_hands() ? seq.pose_hand.to(torch::kFloat64)
                                        : torch::zeros({n, 90}, torch::kFloat64);
  SmplParams p;
  p.poses = torch::cat({seq.root_orient.to(torch::kFloat64), seq.pose_body.to(torch::kFloat64), hands}, 1);
  p.trans = seq.trans.to(torch::kFloat64);
  p.betas = seq.betas.defined() ? seq.betas.to(torch::kFloat64).reshape({-1})
                                : torch::zeros({0}, torch::kFloat64);
  return p;
}

SmplParams ReadSmplParams(const Npz& npz, const std::string& prefix) {
  const std::string where = npz.path().empty() ? std::string("npz") : npz.path();
  SmplParams p;
  if (npz.Has(prefix + "poses")) {
    p.poses = npz.Tensor(prefix + "poses").to(torch::kFloat64);
    if (p.poses.dim() != 2 || p.poses.size(1) % 3 != 0 || p.poses.size(1) < 3 * kNumBodyJoints) {
      throw Error(where, "'" + prefix + "poses' must be [N,3K] with K >= 22 joints");
    }
  } else if (npz.Has(prefix + "root_orient") && npz.Has(prefix + "pose_body")) {
    const torch::Tensor root = npz.Tensor(prefix + "root_orient").to(torch::kFloat64);
    const torch::Tensor body = npz.Tensor(prefix + "pose_body").to(torch::kFloat64);
    if (root.dim() != 2 || root.size(1) != 3 || body.dim() != 2 || body.size(1) != 63 ||
        root.size(0) != body.size(0)) {
      throw Error(where, "'" + prefix + "root_orient' / '" + prefix +
                             "pose_body' must be [N,3] and [N,63]");
    }
    p.poses = torch::cat({root, body}, 1);
  } else {
    return p;
  }
  if (!npz.Has(prefix + "trans")) throw Error(where, "pose parameters without '" + prefix + "trans'");
  p.trans = npz.Tensor(prefix + "trans").to(torch::kFloat64);
  if (p.trans.dim() != 2 || p.trans.size(1) != 3 || p.trans.size(0) != p.poses.size(0)) {
    throw MakeError(where, "'", prefix, "trans' must be [", p.poses.size(0), ",3]");
  }
  p.betas = torch::zeros({0}, torch::kFloat64);
  if (npz.Has(prefix + "betas")) {
    torch::Tensor b = npz.Tensor(prefix + "betas").to(torch::kFloat64);
    if (b.dim() == 2) b = b.mean(0);  // per-frame rows agree: AMASS shape is per subject
    if (b.dim() != 1) throw Error(where, "'" + prefix + "betas' must be [B], [1,B] or [N,B]");
    p.betas = b;
  }
  if (!torch::isfinite(p.poses).all().item<bool>() || !torch::isfinite(p.trans).all().item<bool>()) {
    throw Error(where, "non-finite values in '" + prefix + "poses' or '" + prefix + "trans'");
  }
  return p;
}

torch::Tensor PosedJoints(const SmplParams& params, const BodyModel& body, torch::Tensor* vertices) {
  const int64_t n = params.num_frames();
  const int64_t j = body.num_joints();
  if (j < kNumBodyJoints) throw MakeError("body model", "has ", j, " joints, need >= 22");
  torch::Tensor betas = params.betas.defined() ? params.betas : torch::zeros({0}, torch::kFloat64);
  betas = betas.narrow(0, 0, std::min<int64_t>(betas.size(0), body.num_betas()));
  if (betas.size(0) == 0) betas = torch::Tensor();  // undefined: the mean shape
  torch::Tensor pose = torch::zeros({n, j, 3}, torch::kFloat64);
  pose.narrow(1, 0, kNumBodyJoints).copy_(params.poses.narrow(1, 0, 3 * kNumBodyJoints).view({n, -1, 3}));
  torch::NoGradGuard no_grad;
  constexpr int64_t kChunk = 64;
  std::vector<torch::Tensor> joints, verts;
  for (int64_t begin = 0; begin < n; begin += kChunk) {
    const int64_t len = std::min(kChunk, n - begin);
    const BodyModel::Output out = body.Forward(pose.narrow(0, begin, len), betas,
                                               params.trans.narrow(0, begin, len), vertices != nullptr);
    joints.push_back(out.joints.narrow(1, 0, kNumBodyJoints).to(torch::kFloat64));
    if (vertices) verts.push_back(out.vertices.to(torch::kFloat64));
  }
  if (vertices) *vertices = torch::cat(verts, 0);
  return torch::cat(joints, 0);
}

}  // namespace mdvae
