// The DVAE state x_t: one frame of motion as a flat vector of D = 201 numbers,
//   trans (3, cm) | root_orient 6D (6, x kRotationScale) |
//   pose_body 21 joints x 6D (126, x kRotationScale) | FK joints 0..21 (66, cm),
// see motion/state_units.h for why these units. Other modules use StateLayout,
// never literal offsets.
#pragma once

#include <torch/torch.h>

#include <cstdint>

#include "motion/motion_sequence.h"
#include "motion/state_units.h"

namespace mdvae {

class BodyModel;

// One contiguous block of the last dimension of a state tensor.
struct StateBlock {
  int64_t offset;
  int64_t size;
  constexpr int64_t end() const { return offset + size; }
  // x[..., offset : offset + size] (a view).
  torch::Tensor Of(const torch::Tensor& x) const { return x.narrow(-1, offset, size); }
};

struct StateLayout {
  static constexpr int64_t kNumPoseJoints = 21;   // pose_body: joints 1..21
  static constexpr int64_t kNumJoints = 22;       // FK joint slots: joints 0..21
  static constexpr StateBlock kTrans{0, 3};
  static constexpr StateBlock kRootOrient{kTrans.end(), 6};
  static constexpr StateBlock kPoseBody{kRootOrient.end(), 6 * kNumPoseJoints};
  static constexpr StateBlock kJoints{kPoseBody.end(), 3 * kNumJoints};
  static constexpr int64_t kDim = kJoints.end();  // 201
};
static_assert(StateLayout::kDim == 201, "state layout changed");

// The state split back into its parts (leading shape [...] of the input).
struct UnpackedState {
  torch::Tensor trans;            // [...,3] metres
  torch::Tensor root_orient_mat;  // [...,3,3] (Gram-Schmidt of the 6D block)
  torch::Tensor pose_body_mat;    // [...,21,3,3]
  torch::Tensor root_orient;      // [...,3] axis-angle
  torch::Tensor pose_body;        // [...,63] axis-angle
  torch::Tensor joints;           // [...,22,3] metres
};

// root_orient [...,3] and pose_body [...,63] axis-angle, trans [...,3] metres,
// joints [...,22,3] metres -> [...,D] in the dtype of root_orient. Differentiable.
torch::Tensor PackState(const torch::Tensor& root_orient, const torch::Tensor& pose_body,
                        const torch::Tensor& trans, const torch::Tensor& joints);
// Inverse of PackState (exact for valid rotations; any 6D is projected by Gram-Schmidt).
UnpackedState UnpackState(const torch::Tensor& x);

// Frames of `seq` as states [N,D] in `dtype`: the joint slots are the body model's FK joints
// 0..21 (BodyModel::Forward, with_vertices = false, betas of the sequence, hand joints at
// zero rotation; betas beyond the model's are dropped), computed in batches of
// `batch_frames`. Same frame as the sequence (world).
torch::Tensor StateFromSequence(const MotionSequence& seq, const BodyModel& body_model,
                                torch::Dtype dtype = torch::kFloat32, int64_t batch_frames = 512);

// FK joints 0..21 of the sequence's frames, [N,22,3] metres in the body model's dtype.
torch::Tensor SequenceJoints(const MotionSequence& seq, const BodyModel& body_model,
                             int64_t batch_frames = 512);

}  // namespace mdvae
