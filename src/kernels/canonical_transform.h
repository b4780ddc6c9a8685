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
// LibTorch-free: the transform and the heading rule; motion/canonical_frame.h applies them to
// tensors, the runtime to buffers.
#pragma once

#include <array>

namespace mdvae {

struct CanonicalTransform {
  double yaw = 0.0;                           // radians, about world +z
  std::array<double, 3> origin{0.0, 0.0, 0.0};  // metres, subtracted before the rotation

  CanonicalTransform Inverse() const;
};

// The heading rule from a root rotation's forward (third column: fx, fy) and right (first
// column: rx, ry) axes' world x and y and the pelvis position's (px, py).
CanonicalTransform CanonicalTransformFromAxes(double fx, double fy, double rx, double ry, double px, double py);

}  // namespace mdvae
