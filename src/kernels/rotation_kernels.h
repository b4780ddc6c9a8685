// Scalar forms of the conversions in geometry/rotations.h for plain loops over contiguous
// buffers (no autograd): the per-frame code of the denoising pipeline handles ~30 frames x 22
// joints at a time, where one eager torch op per formula term costs far more than the math.
// Each function follows its torch counterpart's formula and branches term by term, in double,
// so the two agree to rounding. Matrices are 9 row-major entries acting on column vectors;
// quaternions (w, x, y, z); 6D = the first two columns (c0, c1).
#pragma once

#include <algorithm>
#include <cmath>

namespace mdvae::kernels {

// Rodrigues (AxisAngleToMatrix), Taylor branch below theta^2 = 1e-6.
inline void AxisAngleToMatrix(const double* aa, double* R) {
  const double x = aa[0], y = aa[1], z = aa[2];
  const double theta2 = x * x + y * y + z * z;
  double a, b;
  if (theta2 < 1e-6) {
    a = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    const double theta = std::sqrt(theta2), half_sin = std::sin(theta * 0.5);
    a = std::sin(theta) / theta;
    b = 2.0 * half_sin * half_sin / (theta * theta);
  }
  const double diag = 1.0 - b * theta2;
  const double bxy = b * x * y, bxz = b * x * z, byz = b * y * z;
  R[0] = diag + b * x * x, R[1] = bxy - a * z, R[2] = bxz + a * y;
  R[3] = bxy + a * z, R[4] = diag + b * y * y, R[5] = byz - a * x;
  R[6] = bxz - a * y, R[7] = byz + a * x, R[8] = diag + b * z * z;
}

// Shepperd's method (MatrixToQuaternion): unit q with w >= 0.
inline void MatrixToQuaternion(const double* R, double* q) {
  const double r00 = R[0], r01 = R[1], r02 = R[2], r10 = R[3], r11 = R[4], r12 = R[5], r20 = R[6],
               r21 = R[7], r22 = R[8];
  const double t[4] = {1.0 + r00 + r11 + r22, 1.0 + r00 - r11 - r22, 1.0 - r00 + r11 - r22,
                       1.0 - r00 - r11 + r22};
  int best = 0;  // the first maximum, like argmax
  for (int i = 1; i < 4; ++i) {
    if (t[i] > t[best]) best = i;
  }
  const double s = std::sqrt(std::max(t[best], 0.1));
  const double wx = r21 - r12, wy = r02 - r20, wz = r10 - r01;
  const double xy = r01 + r10, xz = r02 + r20, yz = r12 + r21;
  const double ss = s * s, d = 2.0 * s;
  double c[4];
  switch (best) {
    case 0: c[0] = ss, c[1] = wx, c[2] = wy, c[3] = wz; break;
    case 1: c[0] = wx, c[1] = ss, c[2] = xy, c[3] = xz; break;
    case 2: c[0] = wy, c[1] = xy, c[2] = ss, c[3] = yz; break;
    default: c[0] = wz, c[1] = xz, c[2] = yz, c[3] = ss; break;
  }
  for (double& v : c) v /= d;
  const double norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
  const double sign = c[0] / norm < 0 ? -1.0 : 1.0;
  for (int i = 0; i < 4; ++i) q[i] = c[i] / norm * sign;
}

// QuaternionToAxisAngle: angle in [0, pi], Taylor branch below |v|^2 = 1e-8.
inline void QuaternionToAxisAngle(const double* q_in, double* aa) {
  const double norm = std::sqrt(q_in[0] * q_in[0] + q_in[1] * q_in[1] + q_in[2] * q_in[2] + q_in[3] * q_in[3]);
  double q[4];
  for (int i = 0; i < 4; ++i) q[i] = q_in[i] / norm;
  if (q[0] < 0) {
    for (double& v : q) v = -v;
  }
  const double w = q[0];
  const double s2 = q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  double scale;
  if (s2 < 1e-8) {
    scale = 2.0 / w - (2.0 / 3.0) * s2 / (w * w * w);
  } else {
    const double s = std::sqrt(s2);
    scale = 2.0 * std::atan2(s, w) / s;
  }
  for (int i = 0; i < 3; ++i) aa[i] = q[i + 1] * scale;
}

inline void MatrixToAxisAngle(const double* R, double* aa) {
  double q[4];
  MatrixToQuaternion(R, q);
  QuaternionToAxisAngle(q, aa);
}

// Gram-Schmidt of the two columns (Rot6dToMatrix), each norm clamped at 1e-12.
inline void Rot6dToMatrix(const double* r6, double* R) {
  const double* a1 = r6;
  const double* a2 = r6 + 3;
  const double n1 = std::max(std::sqrt(a1[0] * a1[0] + a1[1] * a1[1] + a1[2] * a1[2]), 1e-12);
  const double b1[3] = {a1[0] / n1, a1[1] / n1, a1[2] / n1};
  const double dot = b1[0] * a2[0] + b1[1] * a2[1] + b1[2] * a2[2];
  const double u2[3] = {a2[0] - dot * b1[0], a2[1] - dot * b1[1], a2[2] - dot * b1[2]};
  const double n2 = std::max(std::sqrt(u2[0] * u2[0] + u2[1] * u2[1] + u2[2] * u2[2]), 1e-12);
  const double b2[3] = {u2[0] / n2, u2[1] / n2, u2[2] / n2};
  const double b3[3] = {b1[1] * b2[2] - b1[2] * b2[1], b1[2] * b2[0] - b1[0] * b2[2],
                        b1[0] * b2[1] - b1[1] * b2[0]};
  for (int i = 0; i < 3; ++i) R[3 * i] = b1[i], R[3 * i + 1] = b2[i], R[3 * i + 2] = b3[i];
}

// MatrixToRot6d: (c0, c1).
inline void MatrixToRot6d(const double* R, double* r6) {
  for (int i = 0; i < 3; ++i) r6[i] = R[3 * i], r6[3 + i] = R[3 * i + 1];
}

}  // namespace mdvae::kernels
