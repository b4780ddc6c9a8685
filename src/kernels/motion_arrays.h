// SMPL parameters of N frames as plain arrays: what the LibTorch-free stages (the export fit's
// results, the body BVH writer, the runtime's outputs) take and give. motion/motion_sequence.h's
// MotionArraysOf converts a MotionSequence.
#pragma once

#include <cstdint>
#include <vector>

namespace mdvae {

// Root and 21 body joints, axis-angle (world z up, metres); no hands.
struct MotionArrays {
  std::vector<double> root_orient;  // [N*3]
  std::vector<double> pose_body;    // [N*63]
  std::vector<double> trans;        // [N*3] metres
  std::vector<double> betas;        // [K]
  bool empty() const { return root_orient.empty(); }
  int64_t frames() const { return static_cast<int64_t>(root_orient.size() / 3); }
};

}  // namespace mdvae
