// HuMoR's first-frame canonicalisation of a motion window: a rigid motion about the
// world z (up) axis plus a horizontal translation, after which frame 0's pelvis stands
// at x = y = 0 (height kept) and frame 0's body faces world +y.
//
// Choices (documented here, relied on by the windows and prior modules):
//  - The origin is the pelvis joint from FK (trans + the rest pelvis J_0(beta) in SMPL,
//    which rotates about the pelvis), not `trans`, so the body really stands at x=y=0.
//  - Heading = the body's forward axis (the model's +z in its rest frame, i.e. column 2
//    of the root rotation) projected on the world xy plane. It is turned to world +y, the
//    direction HuMoR's aligned frame faces (HuMoR maps the body's right to +x, z up, so
//    forward = +y). If the forward axis is within 1e-6 of vertical, the body's right
//    axis (-column 0) is turned to +x instead.
// The transform maps a world point p to Rz(yaw) * (p - origin); its Inverse() is again
// such a transform, so every Transform* function also maps canonical back to world.
#pragma once

#include <torch/torch.h>

#include <array>
#include <vector>

#include "kernels/canonical_transform.h"
#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

// Rz(yaw) [3,3] of a transform in `dtype`.
torch::Tensor RotationOf(const CanonicalTransform& t, torch::Dtype dtype = torch::kFloat64);

// The transform that canonicalises a frame with root rotation `root_rotation` [3,3] and
// pelvis joint position `pelvis` [3] (metres).
CanonicalTransform CanonicalTransformFromFrame(const torch::Tensor& root_rotation,
                                               const torch::Tensor& pelvis);

// Points [...,3] in metres (e.g. joints) -> Rz (p - origin).
torch::Tensor TransformPoints(const CanonicalTransform& t, const torch::Tensor& points);
// Root orientation: rotation matrices [...,3,3] -> Rz R; axis-angle [...,3] -> aa(Rz R).
torch::Tensor TransformRotations(const CanonicalTransform& t, const torch::Tensor& rotations);
torch::Tensor TransformRootOrient(const CanonicalTransform& t, const torch::Tensor& root_orient);
// SMPL's trans: the pelvis is trans + rest_pelvis (rest_pelvis = J_0(beta), [3] or [...,3],
// metres), so trans' = Rz (trans + rest_pelvis - origin) - rest_pelvis.
torch::Tensor TransformTrans(const CanonicalTransform& t, const torch::Tensor& trans,
                             const torch::Tensor& rest_pelvis);
// root_orient and trans of a sequence (pose_body, hands, betas unchanged).
MotionSequence TransformSequence(const CanonicalTransform& t, const MotionSequence& seq,
                                 const torch::Tensor& rest_pelvis);
// States [...,D] (motion/motion_state.h): trans, the root 6D block and the joint slots.
// The rest pelvis offset is read from each frame itself (joint slot 0 minus trans).
torch::Tensor TransformState(const CanonicalTransform& t, const torch::Tensor& x);

// The batched forms, one transform per window: x [W,...,D] / points [W,...,3], transform k
// applied to row k (what windowing a long clip needs: a few ops for all windows, not a few
// per window). Equal to TransformState / TransformPoints row by row.
torch::Tensor TransformStates(const std::vector<CanonicalTransform>& t, const torch::Tensor& x);
torch::Tensor TransformPointSets(const std::vector<CanonicalTransform>& t, const torch::Tensor& points);
// The canonicalising transforms of frames x [W,D] (CanonicalizeState's of each row).
std::vector<CanonicalTransform> CanonicalTransformsOfStates(const torch::Tensor& x);
// The same rule from root rotations [W,3,3] and pelvis positions [W,3] (metres).
std::vector<CanonicalTransform> CanonicalTransformsOfRoots(const torch::Tensor& root_rotations,
                                                           const torch::Tensor& pelvis_positions);
std::vector<CanonicalTransform> InverseTransforms(const std::vector<CanonicalTransform>& t);

// J_0(beta) of the body model for the sequence's betas: [3] float64, metres.
torch::Tensor RestPelvis(const BodyModel& body_model, const torch::Tensor& betas);

struct CanonicalSequence {
  MotionSequence seq;            // canonical
  CanonicalTransform transform;  // world -> canonical
};
// Canonicalises from frame 0 (rest_pelvis as in TransformTrans).
CanonicalSequence CanonicalizeSequence(const MotionSequence& seq, const torch::Tensor& rest_pelvis);
CanonicalSequence CanonicalizeSequence(const MotionSequence& seq, const BodyModel& body_model);

struct CanonicalState {
  torch::Tensor x;               // [N,D] canonical
  CanonicalTransform transform;  // world -> canonical
};
// Canonicalises states [N,D] from frame 0 (pelvis = joint slot 0, heading from the root 6D).
CanonicalState CanonicalizeState(const torch::Tensor& x);

}  // namespace mdvae
