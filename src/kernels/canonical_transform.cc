#include "kernels/canonical_transform.h"

#include <cmath>

namespace mdvae {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

}  // namespace

CanonicalTransform CanonicalTransformFromAxes(double fx, double fy, double rx, double ry, double px, double py) {
  CanonicalTransform t;
  if (std::hypot(fx, fy) > 1e-6) {
    t.yaw = kHalfPi - std::atan2(fy, fx);  // forward -> +y
  } else {
    t.yaw = -std::atan2(-ry, -rx);  // right -> +x
  }
  t.origin = {px, py, 0.0};
  return t;
}

CanonicalTransform CanonicalTransform::Inverse() const {
  // p = Rz(-yaw) (p' + Rz(yaw) o) = Rz(-yaw) (p' - o') with o' = -Rz(yaw) o.
  const double c = std::cos(yaw), s = std::sin(yaw);
  CanonicalTransform inv;
  inv.yaw = -yaw;
  inv.origin = {-(c * origin[0] - s * origin[1]), -(s * origin[0] + c * origin[1]), -origin[2]};
  return inv;
}

}  // namespace mdvae
