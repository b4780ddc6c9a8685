#include "fitting/body_skeleton.h"

#include <string>

#include "common/error.h"
#include "smpl/body_model_data.h"

namespace mdvae {

BodySkeleton MakeBodySkeleton(const torch::Tensor& joint_template,
                              const torch::Tensor& joint_shapedirs,
                              const std::vector<int64_t>& parents) {
  const std::string where = "body model";
  if (joint_template.dim() != 2 || joint_template.size(1) != 3 ||
      joint_template.size(0) < kFitJoints) {
    throw MakeError(where, "joint template must be [J>=22,3], got ", joint_template.sizes());
  }
  const int64_t num_joints = joint_template.size(0);
  if (joint_shapedirs.dim() != 3 || joint_shapedirs.size(0) != num_joints ||
      joint_shapedirs.size(1) != 3) {
    throw MakeError(where, "joint shapedirs must be [", num_joints, ",3,B], got ",
                    joint_shapedirs.sizes());
  }
  if (static_cast<int64_t>(parents.size()) != num_joints) {
    throw MakeError(where, "parents has ", parents.size(), " entries for ", num_joints,
                    " joints");
  }
  BodySkeleton s;
  s.model_num_betas = joint_shapedirs.size(2);
  s.parents.resize(kFitJoints);
  for (int j = 0; j < kFitJoints; ++j) {
    const int64_t p = parents[j];
    if ((j == 0 && p != -1) || (j > 0 && (p < 0 || p >= j))) {
      throw MakeError(where, "joint ", j, " has parent ", p,
                      " (joints 0..21 must form a tree rooted at 0, parents first)");
    }
    s.parents[j] = static_cast<int>(p);
  }
  const torch::Tensor t = joint_template.to(torch::kFloat64).contiguous();
  const torch::Tensor d = joint_shapedirs.to(torch::kFloat64).contiguous();
  const auto ta = t.accessor<double, 2>();
  const auto da = d.accessor<double, 3>();
  const int64_t used_betas = std::min<int64_t>(kFitBetas, s.model_num_betas);
  s.joint_template.assign(kFitJoints * 3, 0.0);
  s.joint_shapedirs.assign(kFitJoints * 3 * kFitBetas, 0.0);
  for (int j = 0; j < kFitJoints; ++j) {
    for (int k = 0; k < 3; ++k) {
      s.joint_template[3 * j + k] = ta[j][k];
      for (int64_t b = 0; b < used_betas; ++b) {
        s.joint_shapedirs[(3 * j + k) * kFitBetas + b] = da[j][k][b];
      }
    }
  }
  return s;
}

BodySkeleton MakeBodySkeleton(const BodyModelData& data) {
  const torch::Tensor reg = data.j_regressor.to(torch::kFloat64);
  const torch::Tensor tmpl = reg.matmul(data.v_template.to(torch::kFloat64));          // [J,3]
  const torch::Tensor dirs =
      torch::einsum("jv,vkb->jkb", {reg, data.shapedirs.to(torch::kFloat64)});         // [J,3,B]
  return MakeBodySkeleton(tmpl, dirs, data.parents);
}

std::vector<double> SkeletonRestJoints(const BodySkeleton& s, const double* betas) {
  std::vector<double> rest(s.joint_template);
  for (int i = 0; i < kFitJoints * 3; ++i) {
    for (int b = 0; b < kFitBetas; ++b) rest[i] += s.joint_shapedirs[i * kFitBetas + b] * betas[b];
  }
  return rest;
}

}  // namespace mdvae
