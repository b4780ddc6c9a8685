// Rotation representations as batched, differentiable LibTorch functions.
// Every function accepts any leading shape [..., k] and float32 or float64
// tensors; rotation matrices act on column vectors; quaternions are (w,x,y,z).
// Small-angle branches use Taylor series so that values AND gradients are
// finite and exact at the identity.
#pragma once

#include <torch/torch.h>

#include <string>

namespace mdvae {

// Rodrigues' formula: [...,3] axis-angle (axis * angle, radians) -> [...,3,3].
torch::Tensor AxisAngleToMatrix(const torch::Tensor& aa);
// [...,3,3] -> [...,3] with the angle in [0, pi] (via the quaternion, robust near pi).
torch::Tensor MatrixToAxisAngle(const torch::Tensor& R);

// The first two COLUMNS of R: [...,6] = (c0, c1).
torch::Tensor MatrixToRot6d(const torch::Tensor& R);
// Gram-Schmidt on the two 3-vectors (Zhou et al. 2019): [...,6] -> [...,3,3].
torch::Tensor Rot6dToMatrix(const torch::Tensor& r6);

// (w,x,y,z), need not be unit (it is normalised) -> [...,3,3].
torch::Tensor QuaternionToMatrix(const torch::Tensor& q);
// [...,3,3] -> unit (w,x,y,z) with w >= 0 (Shepperd's method, stable for all R).
torch::Tensor MatrixToQuaternion(const torch::Tensor& R);
torch::Tensor AxisAngleToQuaternion(const torch::Tensor& aa);
// Angle in [0, pi] (q and -q give the same result).
torch::Tensor QuaternionToAxisAngle(const torch::Tensor& q);

// Spherical interpolation along the shortest path (q1 is negated when
// q0.q1 < 0); falls back to normalised lerp when the angle is tiny.
// q0, q1: [...,4]; t: [...] or [...,1] (broadcast). t = 0 -> q0, t = 1 -> +-q1.
torch::Tensor QuaternionSlerp(const torch::Tensor& q0, const torch::Tensor& q1,
                              const torch::Tensor& t);

// Tait-Bryan angles: `order` names three distinct axes ("XYZ", "ZXY", ...,
// case-insensitive) applied left to right: "ZXY" is R = Rz(a0) * Rx(a1) * Ry(a2),
// the BVH convention. Throws mdvae::Error for any other order string.
torch::Tensor EulerToMatrix(const torch::Tensor& angles_rad, const std::string& order);
// Inverse of EulerToMatrix: the middle angle in [-pi/2, pi/2], the others in
// (-pi, pi]; at gimbal lock the last angle is set to 0.
torch::Tensor MatrixToEuler(const torch::Tensor& R, const std::string& order);

}  // namespace mdvae
