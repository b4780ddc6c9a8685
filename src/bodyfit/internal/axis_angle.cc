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

void WriteEquivalentNear(const double* v, const double* near, double* out) {
  const double angle = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  double best[3] = {v[0], v[1], v[2]};
  if (angle >= 1e-9) {
    double best_distance = INFINITY;
    for (int m = -1; m <= 1; ++m) {
      const double scale = (angle + 2 * M_PI * m) / angle;
      double d = 0;
      for (int k = 0; k < 3; ++k) d += (scale * v[k] - near[k]) * (scale * v[k] - near[k]);
      if (d < best_distance) {
        best_distance = d;
        for (int k = 0; k < 3; ++k) best[k] = scale * v[k];
      }
    }
  }
  for (int k = 0; k < 3; ++k) out[k] = best[k];
}

void WriteAxisAngleNear(const Eigen::Matrix3d& R, const double* near, double* out) {
  const Eigen::AngleAxisd aa(R);
  double v[3];
  for (int k = 0; k < 3; ++k) {
    v[k] = aa.axis()[k] * aa.angle();
    if (!std::isfinite(v[k])) v[k] = 0.0;
  }
  WriteEquivalentNear(v, near, out);
}

}  // namespace mdvae
