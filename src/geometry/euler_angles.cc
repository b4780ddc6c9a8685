// Tait-Bryan Euler angles in any of the six axis orders (rotations.h).
#include <array>
#include <cctype>

#include "common/error.h"
#include "geometry/internal/rotation_checks.h"
#include "geometry/rotations.h"

namespace mdvae {
namespace {

struct EulerOrder {
  std::array<int, 3> axis;  // 0 = X, 1 = Y, 2 = Z, applied left to right
  double parity;            // +1 for XYZ, YZX, ZXY (cyclic), -1 otherwise
};

EulerOrder ParseOrder(const std::string& order, const std::string& fn) {
  EulerOrder o{};
  bool ok = order.size() == 3;
  for (size_t n = 0; ok && n < 3; ++n) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(order[n])));
    ok = c >= 'X' && c <= 'Z';
    o.axis[n] = c - 'X';
  }
  ok = ok && o.axis[0] != o.axis[1] && o.axis[1] != o.axis[2] && o.axis[0] != o.axis[2];
  if (!ok) {
    throw MakeError(fn, "Euler order '", order,
                    "' is not one of XYZ, XZY, YXZ, YZX, ZXY, ZYX");
  }
  o.parity = (o.axis[1] - o.axis[0] + 3) % 3 == 1 ? 1.0 : -1.0;
  return o;
}

// Rotation by `angle` [...] about one coordinate axis -> [...,3,3].
torch::Tensor AxisRotation(const torch::Tensor& angle, int axis) {
  const torch::Tensor c = angle.cos(), s = angle.sin();
  const torch::Tensor one = torch::ones_like(angle), zero = torch::zeros_like(angle);
  std::vector<torch::Tensor> m;
  switch (axis) {
    case 0: m = {one, zero, zero, zero, c, -s, zero, s, c}; break;
    case 1: m = {c, zero, s, zero, one, zero, -s, zero, c}; break;
    default: m = {c, -s, zero, s, c, zero, zero, zero, one}; break;
  }
  torch::Tensor flat = torch::stack(m, -1);
  std::vector<int64_t> shape(angle.sizes().begin(), angle.sizes().end());
  shape.push_back(3);
  shape.push_back(3);
  return flat.reshape(shape);
}

torch::Tensor Entry(const torch::Tensor& R, int row, int col) {
  return R.select(-2, row).select(-1, col);
}

}  // namespace

torch::Tensor EulerToMatrix(const torch::Tensor& angles_rad, const std::string& order) {
  const EulerOrder o = ParseOrder(order, "EulerToMatrix");
  CheckLastDims(angles_rad, {3}, "EulerToMatrix");
  const auto a = angles_rad.unbind(-1);
  return torch::matmul(torch::matmul(AxisRotation(a[0], o.axis[0]), AxisRotation(a[1], o.axis[1])),
                       AxisRotation(a[2], o.axis[2]));
}

torch::Tensor MatrixToEuler(const torch::Tensor& R, const std::string& order) {
  const EulerOrder o = ParseOrder(order, "MatrixToEuler");
  CheckLastDims(R, {3, 3}, "MatrixToEuler");
  const int i = o.axis[0], j = o.axis[1], k = o.axis[2];
  const double p = o.parity;
  // With R = Ri(a) Rj(b) Rk(c): row i of R is (cos b cos c, -p cos b sin c,
  // p sin b) in the (i, j, k) slots, and column k is (p sin b, -p sin a cos b,
  // cos a cos b) in the (i, j, k) rows.
  const torch::Tensor r_ii = Entry(R, i, i), r_ij = Entry(R, i, j);
  const torch::Tensor cos_b = (r_ii * r_ii + r_ij * r_ij).clamp_min(1e-30).sqrt();
  const torch::Tensor b = torch::atan2(p * Entry(R, i, k), cos_b);
  const torch::Tensor a_regular = torch::atan2(-p * Entry(R, j, k), Entry(R, k, k));
  const torch::Tensor c_regular = torch::atan2(-p * r_ij, r_ii);
  // Gimbal lock (cos b ~ 0): only a + c or a - c is defined; put it all in a
  // by solving Ri(a) = R Rj(b)^T with c = 0.
  const torch::Tensor gimbal = cos_b < 1e-6;
  const torch::Tensor m = torch::matmul(R, AxisRotation(b, j).transpose(-1, -2));
  const torch::Tensor a_gimbal = torch::atan2(p * Entry(m, k, j), Entry(m, j, j));
  const torch::Tensor a = torch::where(gimbal, a_gimbal, a_regular);
  const torch::Tensor c = torch::where(gimbal, torch::zeros_like(c_regular), c_regular);
  return torch::stack({a, b, c}, -1);
}

}  // namespace mdvae
