// Forward kinematics of a joint chain for any scalar type (double, or ceres::Jet in
// bodyfit/body_skeleton_fk.h), the SMPL convention of BodyModel: joint 0 sits at rest_0 + trans
// and rotates about itself; G_j = G_parent(j) R_j and x_j = x_parent(j) + G_parent(j) (rest_j -
// rest_parent(j)). The one chain behind the denoiser's per-frame loops
// (denoise/state_joints.cc) and the Ceres fits' costs.
#pragma once

#include <cstdint>

namespace mdvae {

// parents: any indexable container, parents[0] < 0 and parents[j] < j; rest [J*3] (scalar R:
// double or T), local [J*9] row-major local rotations, trans [3] -> joints [J*3] world
// positions; global [J*9] receives the world rotations (the caller's buffer).
template <typename T, typename R, typename Parents>
void ChainJointPositions(const Parents& parents, int64_t J, const R* rest, const T* local, const T* trans, T* joints,
                         T* global) {
  for (int k = 0; k < 9; ++k) global[k] = local[k];
  for (int k = 0; k < 3; ++k) joints[k] = T(rest[k]) + trans[k];
  for (int64_t j = 1; j < J; ++j) {
    const int64_t p = parents[j];
    const T* gp = global + 9 * p;
    const T* r = local + 9 * j;
    T* g = global + 9 * j;
    for (int a = 0; a < 3; ++a) {
      for (int c = 0; c < 3; ++c) g[3 * a + c] = gp[3 * a] * r[c] + gp[3 * a + 1] * r[3 + c] + gp[3 * a + 2] * r[6 + c];
    }
    const T ox = T(rest[3 * j] - rest[3 * p]), oy = T(rest[3 * j + 1] - rest[3 * p + 1]),
            oz = T(rest[3 * j + 2] - rest[3 * p + 2]);
    for (int a = 0; a < 3; ++a) {
      joints[3 * j + a] = joints[3 * p + a] + gp[3 * a] * ox + gp[3 * a + 1] * oy + gp[3 * a + 2] * oz;
    }
  }
}

}  // namespace mdvae
