// The DVAE state x_t's layout: one frame of motion as a flat vector of D = 201 numbers,
//   trans (3, cm) | root_orient 6D (6, x kRotationScale) |
//   pose_body 21 joints x 6D (126, x kRotationScale) | FK joints 0..21 (66, cm),
// see kernels/state_units.h for why these units. Other modules use StateLayout, never
// literal offsets. LibTorch-free (the runtime packs states on plain buffers); the tensor
// functions of the state are in motion/motion_state.h.
#pragma once

#include <cstdint>

#include "kernels/state_units.h"

namespace mdvae {

// One contiguous block of the last dimension of a state.
struct StateBlock {
  int64_t offset;
  int64_t size;
  constexpr int64_t end() const { return offset + size; }
  // x[..., offset : offset + size] (a view) of a tensor (anything with narrow(dim, start, length)).
  template <typename Tensor>
  Tensor Of(const Tensor& x) const {
    return x.narrow(-1, offset, size);
  }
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

}  // namespace mdvae
