// The elementary rotation about one coordinate axis, in Eigen doubles, for the loops of the
// BVH code (forward kinematics of a take's Euler channels, and the Euler decomposition of the
// export). Written out entry by entry so that the entries off the axis's plane are exactly 0
// and 1 (Eigen's AngleAxis computes the axis's own diagonal entry as (1 - c) + c).
// Header only, with no LibTorch header, so that bvh/ (built without the LibTorch PCH) can use it.
#pragma once

#include <Eigen/Core>

#include <cmath>

namespace mdvae {

// Rotation by `radians` about axis 0 (x), 1 (y) or 2 (z); acts on column vectors.
inline Eigen::Matrix3d AxisRotation(int axis, double radians) {
  const double c = std::cos(radians), s = std::sin(radians);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case 1: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    default: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}

}  // namespace mdvae
