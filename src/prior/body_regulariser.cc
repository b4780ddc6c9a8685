#include "prior/body_regulariser.h"

#include <memory>
#include <vector>

#include "geometry/rotations.h"
#include "motion/motion_state.h"
#include "kernels/state_units.h"
#include "smpl/body_model.h"

namespace mdvae {

StateToBody MakeBodyRegulariser(const BodyModelData& data, int64_t vertex_stride,
                                torch::Dtype dtype) {
  std::shared_ptr<BodyModel> model;
  int64_t num_vertices = 0;
  if (vertex_stride <= 0) {
    model = std::make_shared<BodyModel>(data, dtype);
  } else {
    const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
    const int64_t V = data.v_template.size(0), J = data.j_regressor.size(0);
    const auto idx = torch::arange(0, V, vertex_stride, torch::kInt64);
    num_vertices = idx.numel();
    const auto jreg = data.j_regressor.to(torch::kFloat64);
    BodyModelData r = data;
    // Appended "joint vertices": rest position and shape directions of each joint, no
    // pose blend shapes, skinned rigidly to that joint; the regressor picks them alone,
    // so the rest joints (and hence every transform) equal the full model's.
    r.v_template = torch::cat({data.v_template.index_select(0, idx).to(torch::kFloat64),
                               jreg.matmul(data.v_template.to(torch::kFloat64))});
    r.shapedirs = torch::cat({data.shapedirs.index_select(0, idx).to(torch::kFloat64),
                              torch::einsum("jv,vkb->jkb", {jreg, data.shapedirs.to(torch::kFloat64)})});
    r.posedirs = torch::cat({data.posedirs.index_select(0, idx).to(torch::kFloat64),
                             torch::zeros({J, 3, data.posedirs.size(2)}, f64)});
    r.j_regressor = torch::cat({torch::zeros({J, num_vertices}, f64), torch::eye(J, f64)}, 1);
    r.weights = torch::cat({data.weights.index_select(0, idx).to(torch::kFloat64), torch::eye(J, f64)});
    r.faces = torch::zeros({0, 3}, torch::kInt64);
    model = std::make_shared<BodyModel>(r, dtype);
  }
  return [model, num_vertices](const torch::Tensor& states) {
    // Only the rotation matrices and trans (UnpackState would also build axis-angles).
    const int64_t n = states.size(0), J = model->num_joints();
    const int64_t nb = StateLayout::kNumJoints;  // root + 21 posed body joints
    const auto six = torch::cat({StateLayout::kRootOrient.Of(states), StateLayout::kPoseBody.Of(states)}, -1);
    std::vector<torch::Tensor> rot{Rot6dToMatrix((six / kRotationScale).reshape({n, nb, 6}))};
    if (J > nb) rot.push_back(torch::eye(3, states.options()).expand({n, J - nb, 3, 3}));
    const auto trans = StateLayout::kTrans.Of(states) / kStateUnitsPerMetre;
    const auto out = model->ForwardRotations(torch::cat(rot, 1), torch::Tensor(), trans,
                                             /*with_vertices=*/num_vertices > 0);
    BodyPoints p;
    p.joints = out.joints.narrow(1, 0, nb) * kStateUnitsPerMetre;
    if (num_vertices > 0) p.vertices = out.vertices.narrow(1, 0, num_vertices) * kStateUnitsPerMetre;
    return p;
  };
}

}  // namespace mdvae
