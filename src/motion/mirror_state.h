// Left-right mirroring of DVAE states (kernels/state_layout.h): the reflection of the motion
// through the plane x = 0, with every left joint exchanged for its right twin. The prior's
// training augments its windows with it (TrainerOptions::mirror_probability): a mirrored take
// is as plausible a motion as the take itself, and it doubles the poses the prior sees.
//
// In a canonical window (motion/canonical_frame.h: frame 0's pelvis at x = y = 0, facing +y,
// its right towards +x) x = 0 is the body's sagittal plane, so a mirrored canonical window is
// again canonical. The map is linear in the state:
//  - rotations (root and the 21 body joints, each 6D = columns c0, c1) become M R M with
//    M = diag(-1, 1, 1), both for the world's x and the body's lateral axis (SMPL's x), so
//    c0 -> (c0x, -c0y, -c0z) and c1 -> (-c1x, c1y, c1z); each body joint takes its twin's;
//  - joint slots become M p of the twin joint;
//  - trans: the pelvis is trans + J_0(beta) with J_0 fixed in the body, so the mirrored pelvis
//    M p_0 gives trans' = M p_0 - (p_0 - trans), i.e. trans_x' = trans_x - 2 p_0x.
// Exact (the mirrored rotations' FK gives the mirrored joint slots) for a body whose rest
// skeleton and shape directions are left-right symmetric, as data/body/neutral.npz is; for a
// measured body such as SMPL's the joint slots differ from that FK by the body's own asymmetry.
#pragma once

#include <torch/torch.h>

#include <array>

namespace mdvae {

// The twin of each of SMPL's joints 0..21 (itself for the spine, neck and head).
const std::array<int64_t, 22>& MirrorJointTwins();

// x [..., D] (any leading shape, any floating dtype) -> the mirrored states, same shape.
// Its own inverse. Throws mdvae::Error unless the last dimension is StateLayout::kDim.
torch::Tensor MirrorStates(const torch::Tensor& x);

}  // namespace mdvae
