#include "bodyfit/internal/axis_angle.h"

#include <cmath>

namespace mdvae {

Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Matrix3d AxisAngleMatrix(const double* v) {
  const Eigen::Vector3d a(v[0], v[1], v[2]);
  const double angle = a.norm();
  return angle < 1e-12 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(angle, a / angle).toRotationMatrix();
}

void WriteAxisAngleNear(const Eigen::Matrix3d& R, const double* near, double* out) {
  const Eigen::AngleAxisd aa(R);
  const Eigen::Vector3d v = aa.axis() * aa.angle();
  double best = INFINITY;
  for (int m = -1; m <= 1; ++m) {
    const double angle = aa.angle() + 2 * M_PI * m;
    if (aa.angle() < 1e-12 && m != 0) continue;
    const Eigen::Vector3d c = aa.angle() < 1e-12 ? v : Eigen::Vector3d(aa.axis() * angle);
    const double d = (c - Eigen::Vector3d(near[0], near[1], near[2])).squaredNorm();
    if (d < best) {
      best = d;
      for (int k = 0; k < 3; ++k) out[k] = std::isfinite(c[k]) ? c[k] : 0.0;
    }
  }
}

}  // namespace mdvae
