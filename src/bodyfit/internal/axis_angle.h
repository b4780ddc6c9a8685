// Axis-angle <-> rotation matrix for the fit's local rotations (Eigen), shared by the start, the
// costs and the passes that rewrite rotations after the solve.
#pragma once

#include <Eigen/Geometry>

namespace mdvae {

// [v]x, the matrix of v x (.).
Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& v);

// The rotation of the axis-angle v[0..2] (the identity for a zero vector).
Eigen::Matrix3d AxisAngleMatrix(const double* v);

// The equivalent of the axis-angle v[0..2] (angle + 2 pi m about its axis, m in -1..1) nearest
// `near`, written to out[0..2] (which may be v): the rotation vectors of one rotation differ by
// whole turns, and a sequence that jumps between them is not continuous though its rotations
// are. A v below 1e-9 rad has no axis to turn about and is copied.
void WriteEquivalentNear(const double* v, const double* near, double* out);

// The axis-angle of R nearest `near` among its equivalents (WriteEquivalentNear), so that a
// rewritten rotation does not jump by 2 pi against its neighbours; written to out[0..2].
void WriteAxisAngleNear(const Eigen::Matrix3d& R, const double* near, double* out);

}  // namespace mdvae
