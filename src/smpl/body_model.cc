#include "smpl/body_model.h"

#include "common/error.h"
#include "geometry/shape_string.h"
#include "geometry/rotations.h"

namespace mdvae {
namespace {

torch::Tensor LongTensor(const std::vector<int64_t>& v) {
  return torch::tensor(v, torch::kLong);
}

}  // namespace

BodyModel::BodyModel(const BodyModelData& data, torch::Dtype dtype) : dtype_(dtype) {
  if (dtype != torch::kFloat32 && dtype != torch::kFloat64) {
    throw MakeError(source_, "dtype must be float32 or float64");
  }
  ValidateBodyModelData(data, source_);
  torch::NoGradGuard no_grad;
  const int64_t V = data.num_vertices(), J = data.num_joints();
  num_vertices_ = V;
  num_betas_ = data.num_betas();
  parents_ = data.parents;
  gender_ = data.gender;
  faces_ = data.faces.defined() ? data.faces.to(torch::kLong) : torch::zeros({0, 3}, torch::kLong);
  const auto f64 = [](const torch::Tensor& t) { return t.to(torch::kFloat64); };
  const auto out = [&](const torch::Tensor& t) { return t.to(dtype_).contiguous(); };
  v_template_ = out(data.v_template);
  shapedirs_t_ = out(data.shapedirs.permute({2, 0, 1}).reshape({num_betas_, V * 3}));
  posedirs_t_ = out(data.posedirs.permute({2, 0, 1}).reshape({9 * (J - 1), V * 3}));
  weights_ = out(data.weights);
  // Joint regression commutes with the (linear) shape blend shapes, so the
  // rest joints are precomputed in float64 as an affine function of betas.
  joint_template_ = out(torch::matmul(f64(data.j_regressor), f64(data.v_template)));
  const torch::Tensor jsd =
      torch::einsum("jv,vdb->jdb", {f64(data.j_regressor), f64(data.shapedirs)});
  joint_shapedirs_ = out(jsd);
  joint_shapedirs_t_ = out(jsd.permute({2, 0, 1}).reshape({num_betas_, J * 3}));

  // Level order for FK: every joint's parent sits in the previous level.
  std::vector<int64_t> depth(J, 0), slot(J, 0);
  std::vector<std::vector<int64_t>> levels;
  for (int64_t j = 0; j < J; ++j) {
    depth[j] = j == 0 ? 0 : depth[parents_[j]] + 1;
    if (static_cast<int64_t>(levels.size()) <= depth[j]) levels.emplace_back();
    slot[j] = static_cast<int64_t>(levels[depth[j]].size());
    levels[depth[j]].push_back(j);
  }
  std::vector<int64_t> order;
  for (size_t l = 0; l < levels.size(); ++l) {
    level_joints_.push_back(LongTensor(levels[l]));
    std::vector<int64_t> parent_slot;
    for (int64_t j : levels[l]) parent_slot.push_back(l == 0 ? 0 : slot[parents_[j]]);
    level_parent_slot_.push_back(LongTensor(parent_slot));
    order.insert(order.end(), levels[l].begin(), levels[l].end());
  }
  std::vector<int64_t> inverse(J);
  for (int64_t n = 0; n < J; ++n) inverse[order[n]] = n;
  joint_from_level_order_ = LongTensor(inverse);
  std::vector<int64_t> parent_or_self(J);
  for (int64_t j = 0; j < J; ++j) parent_or_self[j] = j == 0 ? 0 : parents_[j];
  parent_index_ = LongTensor(parent_or_self);
  child_mask_ = torch::ones({J, 1}, dtype_);
  child_mask_[0][0] = 0;
}

BodyModel BodyModel::Load(const std::string& path, torch::Dtype dtype) {
  BodyModel model(LoadBodyModelData(path), dtype);
  model.source_ = path;
  return model;
}

torch::Tensor BodyModel::PrepareBetas(const torch::Tensor& betas, int64_t batch) const {
  if (!betas.defined()) return torch::zeros({batch, 0}, dtype_);
  if (!torch::isFloatingType(betas.scalar_type()) || betas.dim() < 1 || betas.dim() > 2 ||
      (betas.dim() == 2 && betas.size(0) != batch && betas.size(0) != 1)) {
    throw MakeError(source_, "betas have shape ", ShapeString(betas), ", expected [", batch,
                    ",K] or [K] floating point");
  }
  const int64_t k = betas.size(-1);
  if (k > num_betas_) {
    throw MakeError(source_, "betas have ", k, " components but the model has ", num_betas_);
  }
  torch::Tensor b = betas.to(dtype_);
  if (b.dim() == 1) b = b.unsqueeze(0);
  return b.size(0) == batch ? b : b.expand({batch, k});
}

torch::Tensor BodyModel::RestJoints(const torch::Tensor& betas) const {
  const int64_t batch = betas.defined() && betas.dim() == 2 ? betas.size(0) : 1;
  const torch::Tensor b = PrepareBetas(betas, batch);
  const int64_t J = num_joints();
  return torch::addmm(joint_template_.reshape({1, J * 3}), b,
                      joint_shapedirs_t_.narrow(0, 0, b.size(1)))
      .view({batch, J, 3});
}

void BodyModel::Kinematics(const torch::Tensor& rotmats, const torch::Tensor& rest_joints,
                           torch::Tensor* world_rot, torch::Tensor* world_pos) const {
  // Offsets from the parent in the rest pose; the root keeps its position.
  const torch::Tensor rel = rest_joints - rest_joints.index_select(1, parent_index_) * child_mask_;
  std::vector<torch::Tensor> rots, poss;
  torch::Tensor prev_rot, prev_pos;
  for (size_t l = 0; l < level_joints_.size(); ++l) {
    const torch::Tensor local_rot = rotmats.index_select(1, level_joints_[l]);
    const torch::Tensor local_off = rel.index_select(1, level_joints_[l]);
    torch::Tensor rot, pos;
    if (l == 0) {
      rot = local_rot;
      pos = local_off;
    } else {
      const torch::Tensor parent_rot = prev_rot.index_select(1, level_parent_slot_[l]);
      rot = torch::matmul(parent_rot, local_rot);
      pos = torch::matmul(parent_rot, local_off.unsqueeze(-1)).squeeze(-1) +
            prev_pos.index_select(1, level_parent_slot_[l]);
    }
    rots.push_back(rot);
    poss.push_back(pos);
    prev_rot = rot;
    prev_pos = pos;
  }
  *world_rot = torch::cat(rots, 1).index_select(1, joint_from_level_order_);
  *world_pos = torch::cat(poss, 1).index_select(1, joint_from_level_order_);
}

BodyModel::Output BodyModel::Forward(const torch::Tensor& pose, const torch::Tensor& betas,
                                     const torch::Tensor& trans, bool with_vertices) const {
  const int64_t J = num_joints();
  const bool ok = pose.defined() && torch::isFloatingType(pose.scalar_type()) &&
                  ((pose.dim() == 3 && pose.size(1) == J && pose.size(2) == 3) ||
                   (pose.dim() == 2 && pose.size(1) == 3 * J));
  if (!ok) {
    throw MakeError(source_, "pose has shape ", ShapeString(pose), ", expected [B,", J,
                    ",3] or [B,", 3 * J, "] axis-angle");
  }
  const torch::Tensor aa = pose.to(dtype_).reshape({pose.size(0), J, 3});
  return ForwardRotations(AxisAngleToMatrix(aa), betas, trans, with_vertices);
}

BodyModel::Output BodyModel::ForwardRotations(const torch::Tensor& rotmats_in,
                                              const torch::Tensor& betas,
                                              const torch::Tensor& trans,
                                              bool with_vertices) const {
  const int64_t J = num_joints(), V = num_vertices_;
  if (!rotmats_in.defined() || !torch::isFloatingType(rotmats_in.scalar_type()) ||
      rotmats_in.dim() != 4 || rotmats_in.size(1) != J || rotmats_in.size(2) != 3 ||
      rotmats_in.size(3) != 3) {
    throw MakeError(source_, "rotations have shape ", ShapeString(rotmats_in), ", expected [B,", J,
                    ",3,3]");
  }
  const int64_t B = rotmats_in.size(0);
  if (trans.defined() &&
      (!torch::isFloatingType(trans.scalar_type()) || trans.dim() < 1 || trans.dim() > 2 ||
       trans.size(-1) != 3 || (trans.dim() == 2 && trans.size(0) != B && trans.size(0) != 1))) {
    throw MakeError(source_, "trans has shape ", ShapeString(trans), ", expected [", B, ",3]");
  }
  const torch::Tensor rotmats = rotmats_in.to(dtype_);
  const torch::Tensor b = PrepareBetas(betas, B);
  const int64_t K = b.size(1);
  const torch::Tensor rest_joints =
      torch::addmm(joint_template_.reshape({1, J * 3}), b, joint_shapedirs_t_.narrow(0, 0, K))
          .view({B, J, 3});
  torch::Tensor world_rot, world_pos;
  Kinematics(rotmats, rest_joints, &world_rot, &world_pos);

  Output result;
  const torch::Tensor offset = trans.defined() ? trans.to(dtype_).reshape({-1, 1, 3}) : torch::Tensor();
  result.joints = offset.defined() ? world_pos + offset : world_pos;
  if (!with_vertices) return result;

  // Shape and pose blend shapes in two fused multiply-adds over V*3.
  const torch::Tensor eye = torch::eye(3, rotmats.options());
  const torch::Tensor pose_feature = (rotmats.narrow(1, 1, J - 1) - eye).reshape({B, 9 * (J - 1)});
  torch::Tensor v = torch::addmm(v_template_.reshape({1, V * 3}), b, shapedirs_t_.narrow(0, 0, K));
  v = torch::addmm(v, pose_feature, posedirs_t_).view({B, V, 3});

  // Skinning: per-joint [R | t - R j_rest] blended by the weights.
  const torch::Tensor t =
      world_pos - torch::matmul(world_rot, rest_joints.unsqueeze(-1)).squeeze(-1);
  const torch::Tensor A = torch::cat({world_rot, t.unsqueeze(-1)}, -1).reshape({B, J, 12});
  const torch::Tensor T = torch::matmul(weights_, A).view({B, V, 3, 4});
  torch::Tensor verts = (T.narrow(-1, 0, 3) * v.unsqueeze(-2)).sum(-1) + T.select(-1, 3);
  result.vertices = offset.defined() ? verts + offset : verts;
  return result;
}

}  // namespace mdvae
