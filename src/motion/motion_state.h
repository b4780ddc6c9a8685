// The DVAE state x_t as tensors: packing, unpacking and the states of a sequence. The layout
// (StateLayout, D = 201) is kernels/state_layout.h.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>

#include "motion/motion_sequence.h"
#include "kernels/state_layout.h"

namespace mdvae {

class BodyModel;

// The foot joints of the 22 joint slots (SMPL order): 7 left_ankle, 8 right_ankle,
// 10 left_foot, 11 right_foot (foot skating, floor contact).
constexpr std::array<int64_t, 4> kFootJoints = {7, 8, 10, 11};

// The lowest of the kFootJoints heights (z, up) per frame of joints [...,22,3] -> [...].
torch::Tensor LowestFootHeights(const torch::Tensor& joints);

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
