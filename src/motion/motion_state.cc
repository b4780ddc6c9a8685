#include "motion/motion_state.h"

#include <algorithm>
#include <vector>

#include "common/error.h"
#include "geometry/rotations.h"
#include "smpl/body_model.h"

namespace mdvae {
namespace {

void CheckLast(const torch::Tensor& t, int64_t size, const char* name) {
  if (!t.defined() || t.dim() < 1 || t.size(-1) != size) {
    throw MakeError("PackState", "'", name, "' must end in ", size);
  }
}

}  // namespace

torch::Tensor PackState(const torch::Tensor& root_orient, const torch::Tensor& pose_body,
                        const torch::Tensor& trans, const torch::Tensor& joints) {
  CheckLast(root_orient, 3, "root_orient");
  CheckLast(pose_body, 3 * StateLayout::kNumPoseJoints, "pose_body");
  CheckLast(trans, 3, "trans");
  CheckLast(joints, 3, "joints");
  const auto dtype = root_orient.scalar_type();
  const auto lead = root_orient.sizes().slice(0, root_orient.dim() - 1);
  std::vector<int64_t> shape(lead.begin(), lead.end());

  auto with_last = [&](int64_t last) {
    std::vector<int64_t> s = shape;
    s.push_back(last);
    return s;
  };
  const torch::Tensor root6 = MatrixToRot6d(AxisAngleToMatrix(root_orient)) * kRotationScale;
  std::vector<int64_t> body_shape = shape;
  body_shape.insert(body_shape.end(), {StateLayout::kNumPoseJoints, 3});
  const torch::Tensor body6 =
      (MatrixToRot6d(AxisAngleToMatrix(pose_body.to(dtype).reshape(body_shape))) * kRotationScale)
          .reshape(with_last(StateLayout::kPoseBody.size));
  const torch::Tensor joints_flat = joints.to(dtype).reshape(with_last(-1));
  if (joints_flat.size(-1) != StateLayout::kJoints.size) {
    throw MakeError("PackState", "'joints' must have ", StateLayout::kNumJoints, " joints");
  }
  return torch::cat({trans.to(dtype) * kStateUnitsPerMetre, root6, body6,
                     joints_flat * kStateUnitsPerMetre},
                    -1);
}

UnpackedState UnpackState(const torch::Tensor& x) {
  if (!x.defined() || x.dim() < 1 || x.size(-1) != StateLayout::kDim) {
    throw MakeError("UnpackState", "state must end in ", StateLayout::kDim);
  }
  const auto lead = x.sizes().slice(0, x.dim() - 1);
  std::vector<int64_t> shape(lead.begin(), lead.end());
  auto with = [&](std::initializer_list<int64_t> tail) {
    std::vector<int64_t> s = shape;
    s.insert(s.end(), tail);
    return s;
  };
  UnpackedState u;
  u.trans = StateLayout::kTrans.Of(x) / kStateUnitsPerMetre;
  u.root_orient_mat = Rot6dToMatrix(StateLayout::kRootOrient.Of(x) / kRotationScale);
  u.pose_body_mat = Rot6dToMatrix(
      (StateLayout::kPoseBody.Of(x) / kRotationScale).reshape(with({StateLayout::kNumPoseJoints, 6})));
  u.root_orient = MatrixToAxisAngle(u.root_orient_mat);
  u.pose_body = MatrixToAxisAngle(u.pose_body_mat).reshape(with({3 * StateLayout::kNumPoseJoints}));
  u.joints = (StateLayout::kJoints.Of(x) / kStateUnitsPerMetre)
                 .reshape(with({StateLayout::kNumJoints, 3}));
  return u;
}

torch::Tensor SequenceJoints(const MotionSequence& seq, const BodyModel& body_model,
                             int64_t batch_frames) {
  ValidateSequence(seq, "sequence");
  const int64_t n = seq.num_frames();
  const auto dtype = body_model.dtype();
  const torch::Tensor pose = BodyPose(seq, body_model.num_joints()).to(dtype);
  const torch::Tensor trans = seq.trans.to(dtype);
  torch::Tensor betas = seq.betas.defined() && seq.betas.numel() > 0
                            ? seq.betas.to(dtype)
                            : torch::zeros({1}, torch::TensorOptions().dtype(dtype));
  if (betas.size(0) > body_model.num_betas()) betas = betas.narrow(0, 0, body_model.num_betas());
  std::vector<torch::Tensor> parts;
  batch_frames = std::max<int64_t>(1, batch_frames);
  torch::NoGradGuard no_grad;
  for (int64_t begin = 0; begin < n; begin += batch_frames) {
    const int64_t len = std::min(batch_frames, n - begin);
    const BodyModel::Output out =
        body_model.Forward(pose.narrow(0, begin, len), betas.unsqueeze(0).expand({len, -1}),
                           trans.narrow(0, begin, len), /*with_vertices=*/false);
    parts.push_back(out.joints.narrow(1, 0, StateLayout::kNumJoints));
  }
  return torch::cat(parts, 0);
}

torch::Tensor StateFromSequence(const MotionSequence& seq, const BodyModel& body_model,
                                torch::Dtype dtype, int64_t batch_frames) {
  const torch::Tensor joints = SequenceJoints(seq, body_model, batch_frames).to(torch::kFloat64);
  return PackState(seq.root_orient, seq.pose_body, seq.trans, joints).to(dtype);
}

torch::Tensor LowestFootHeights(const torch::Tensor& joints) {
  const std::vector<int64_t> feet(kFootJoints.begin(), kFootJoints.end());
  return joints.index_select(-2, torch::tensor(feet)).select(-1, 2).amin(-1);
}

}  // namespace mdvae
