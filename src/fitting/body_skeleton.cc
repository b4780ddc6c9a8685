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
  const torch::Tensor t = joint_template.to(torch::kFloat64).contiguous();
  const torch::Tensor d = joint_shapedirs.to(torch::kFloat64).contiguous();
  return MakeBodySkeleton(std::vector<double>(t.data_ptr<double>(), t.data_ptr<double>() + t.numel()),
                          std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel()), num_joints,
                          joint_shapedirs.size(2), parents);
}

BodySkeleton MakeBodySkeleton(const BodyModelData& data) {
  const torch::Tensor reg = data.j_regressor.to(torch::kFloat64);
  const torch::Tensor tmpl = reg.matmul(data.v_template.to(torch::kFloat64));          // [J,3]
  const torch::Tensor dirs =
      torch::einsum("jv,vkb->jkb", {reg, data.shapedirs.to(torch::kFloat64)});         // [J,3,B]
  return MakeBodySkeleton(tmpl, dirs, data.parents);
}

}  // namespace mdvae
