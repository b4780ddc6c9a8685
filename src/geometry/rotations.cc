#include "geometry/rotations.h"

#include <vector>

#include "common/error.h"
#include "geometry/internal/rotation_checks.h"

namespace mdvae {
namespace {

// [...] x 9 row-major entries -> [...,3,3].
torch::Tensor Matrix3FromEntries(const std::vector<torch::Tensor>& m) {
  torch::Tensor flat = torch::stack(m, -1);
  std::vector<int64_t> shape(flat.sizes().begin(), flat.sizes().end() - 1);
  shape.push_back(3);
  shape.push_back(3);
  return flat.reshape(shape);
}

// Squared angle below which the Taylor branches are used; the truncation
// error there is below 1e-20, and the exact branch never sees theta = 0.
constexpr double kSmallAngleSq = 1e-6;

}  // namespace

torch::Tensor AxisAngleToMatrix(const torch::Tensor& aa) {
  CheckLastDims(aa, {3}, "AxisAngleToMatrix");
  const torch::Tensor theta2 = (aa * aa).sum(-1);
  const torch::Tensor small = theta2 < kSmallAngleSq;
  // The exact branch is evaluated on a safe angle so its gradient is finite
  // where the Taylor branch is selected.
  const torch::Tensor theta = torch::where(small, torch::ones_like(theta2), theta2).sqrt();
  const torch::Tensor half_sin = (theta * 0.5).sin();
  // A = sin(t)/t, B = (1 - cos t)/t^2 = 2 sin^2(t/2)/t^2 (no cancellation).
  const torch::Tensor a_exact = theta.sin() / theta;
  const torch::Tensor b_exact = 2.0 * half_sin * half_sin / (theta * theta);
  const torch::Tensor a_taylor = 1.0 - theta2 / 6.0 + theta2 * theta2 / 120.0;
  const torch::Tensor b_taylor = 0.5 - theta2 / 24.0 + theta2 * theta2 / 720.0;
  const torch::Tensor a = torch::where(small, a_taylor, a_exact);
  const torch::Tensor b = torch::where(small, b_taylor, b_exact);
  const auto c = aa.unbind(-1);
  const torch::Tensor &x = c[0], &y = c[1], &z = c[2];
  // R = I + A [aa]x + B (aa aa^T - theta^2 I)
  const torch::Tensor diag = 1.0 - b * theta2;
  const torch::Tensor bxy = b * x * y, bxz = b * x * z, byz = b * y * z;
  return Matrix3FromEntries({diag + b * x * x, bxy - a * z, bxz + a * y,  //
                             bxy + a * z, diag + b * y * y, byz - a * x,  //
                             bxz - a * y, byz + a * x, diag + b * z * z});
}

torch::Tensor MatrixToQuaternion(const torch::Tensor& R) {
  CheckLastDims(R, {3, 3}, "MatrixToQuaternion");
  const torch::Tensor r = R.flatten(-2);
  const auto e = r.unbind(-1);
  const torch::Tensor &r00 = e[0], &r01 = e[1], &r02 = e[2], &r10 = e[3], &r11 = e[4],
                      &r12 = e[5], &r20 = e[6], &r21 = e[7], &r22 = e[8];
  // 4w^2, 4x^2, 4y^2, 4z^2; they sum to 4, so the largest is >= 1 and the
  // candidate built from it divides by at least 1 (Shepperd 1978).
  const torch::Tensor t = torch::stack({1.0 + r00 + r11 + r22, 1.0 + r00 - r11 - r22,
                                        1.0 - r00 + r11 - r22, 1.0 - r00 - r11 + r22},
                                       -1);
  // Clamping keeps the unused candidates finite (and their zero gradients
  // free of NaN); it never touches the selected one.
  const torch::Tensor s = t.clamp_min(0.1).sqrt();  // 2|q_i|
  const auto si = s.unbind(-1);
  const torch::Tensor wx = r21 - r12, wy = r02 - r20, wz = r10 - r01;  // 4 w q_i
  const torch::Tensor xy = r01 + r10, xz = r02 + r20, yz = r12 + r21;
  const torch::Tensor cand = torch::stack(
      {torch::stack({si[0] * si[0], wx, wy, wz}, -1) / (2.0 * si[0]).unsqueeze(-1),
       torch::stack({wx, si[1] * si[1], xy, xz}, -1) / (2.0 * si[1]).unsqueeze(-1),
       torch::stack({wy, xy, si[2] * si[2], yz}, -1) / (2.0 * si[2]).unsqueeze(-1),
       torch::stack({wz, xz, yz, si[3] * si[3]}, -1) / (2.0 * si[3]).unsqueeze(-1)},
      -2);  // [...,4 candidates,4]
  const torch::Tensor best = t.argmax(-1, /*keepdim=*/true);  // [...,1]
  std::vector<int64_t> index_shape(best.sizes().begin(), best.sizes().end());
  index_shape.push_back(4);
  torch::Tensor q =
      cand.gather(-2, best.unsqueeze(-1).expand(index_shape)).squeeze(-2);
  q = q / q.norm(2, -1, /*keepdim=*/true);
  const torch::Tensor sign = torch::where(q.select(-1, 0) < 0, -torch::ones_like(q.select(-1, 0)),
                                          torch::ones_like(q.select(-1, 0)));
  return q * sign.unsqueeze(-1);
}

torch::Tensor QuaternionToAxisAngle(const torch::Tensor& q_in) {
  CheckLastDims(q_in, {4}, "QuaternionToAxisAngle");
  torch::Tensor q = q_in / q_in.norm(2, -1, /*keepdim=*/true);
  const torch::Tensor w0 = q.select(-1, 0);
  q = q * torch::where(w0 < 0, -torch::ones_like(w0), torch::ones_like(w0)).unsqueeze(-1);
  const torch::Tensor w = q.select(-1, 0);
  const torch::Tensor v = q.narrow(-1, 1, 3);
  const torch::Tensor s2 = (v * v).sum(-1);
  const torch::Tensor small = s2 < 1e-8;
  const torch::Tensor s = torch::where(small, torch::ones_like(s2), s2).sqrt();
  // angle / s = 2 atan2(s, w) / s; for small s, 2/w - (2/3) s^2 / w^3.
  const torch::Tensor scale_exact = 2.0 * torch::atan2(s, w) / s;
  const torch::Tensor scale_taylor = 2.0 / w - (2.0 / 3.0) * s2 / (w * w * w);
  return v * torch::where(small, scale_taylor, scale_exact).unsqueeze(-1);
}

torch::Tensor MatrixToAxisAngle(const torch::Tensor& R) {
  CheckLastDims(R, {3, 3}, "MatrixToAxisAngle");
  return QuaternionToAxisAngle(MatrixToQuaternion(R));
}

torch::Tensor AxisAngleToQuaternion(const torch::Tensor& aa) {
  CheckLastDims(aa, {3}, "AxisAngleToQuaternion");
  const torch::Tensor theta2 = (aa * aa).sum(-1);
  const torch::Tensor small = theta2 < kSmallAngleSq;
  const torch::Tensor theta = torch::where(small, torch::ones_like(theta2), theta2).sqrt();
  // sin(t/2)/t and cos(t/2) with their Taylor series.
  const torch::Tensor k = torch::where(small, 0.5 - theta2 / 48.0 + theta2 * theta2 / 3840.0,
                                       (theta * 0.5).sin() / theta);
  const torch::Tensor w = torch::where(small, 1.0 - theta2 / 8.0 + theta2 * theta2 / 384.0,
                                       (theta * 0.5).cos());
  return torch::cat({w.unsqueeze(-1), aa * k.unsqueeze(-1)}, -1);
}

torch::Tensor QuaternionToMatrix(const torch::Tensor& q) {
  CheckLastDims(q, {4}, "QuaternionToMatrix");
  const auto c = q.unbind(-1);
  const torch::Tensor &w = c[0], &x = c[1], &y = c[2], &z = c[3];
  const torch::Tensor s = 2.0 / (q * q).sum(-1);  // normalises a non-unit q
  return Matrix3FromEntries({1.0 - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y),
                             s * (x * y + w * z), 1.0 - s * (x * x + z * z), s * (y * z - w * x),
                             s * (x * z - w * y), s * (y * z + w * x), 1.0 - s * (x * x + y * y)});
}

torch::Tensor MatrixToRot6d(const torch::Tensor& R) {
  CheckLastDims(R, {3, 3}, "MatrixToRot6d");
  return torch::cat({R.select(-1, 0), R.select(-1, 1)}, -1);
}

torch::Tensor Rot6dToMatrix(const torch::Tensor& r6) {
  CheckLastDims(r6, {6}, "Rot6dToMatrix");
  const torch::Tensor a1 = r6.narrow(-1, 0, 3);
  const torch::Tensor a2 = r6.narrow(-1, 3, 3);
  const torch::Tensor b1 = a1 / a1.norm(2, -1, true).clamp_min(1e-12);
  const torch::Tensor u2 = a2 - (b1 * a2).sum(-1, true) * b1;
  const torch::Tensor b2 = u2 / u2.norm(2, -1, true).clamp_min(1e-12);
  const torch::Tensor b3 = torch::cross(b1, b2, -1);
  return torch::stack({b1, b2, b3}, -1);  // columns
}

torch::Tensor QuaternionSlerp(const torch::Tensor& q0_in, const torch::Tensor& q1_in,
                              const torch::Tensor& t_in) {
  CheckLastDims(q0_in, {4}, "QuaternionSlerp");
  CheckLastDims(q1_in, {4}, "QuaternionSlerp");
  const torch::Tensor q0 = q0_in / q0_in.norm(2, -1, true);
  torch::Tensor q1 = q1_in / q1_in.norm(2, -1, true);
  torch::Tensor t = t_in.to(q0.scalar_type());
  if (!(t.dim() >= 1 && t.dim() == std::max(q0.dim(), q1.dim()) && t.size(-1) == 1)) {
    t = t.unsqueeze(-1);
  }
  torch::Tensor dot = (q0 * q1).sum(-1, true);
  const torch::Tensor flip = dot < 0;
  q1 = torch::where(flip, -q1, q1);
  dot = torch::where(flip, -dot, dot);
  // Below about 1e-5 rad (double) / 1.4e-2 rad (float) normalised lerp is
  // within rounding of slerp and acos would lose precision / its gradient.
  const double near_one = q0.scalar_type() == torch::kFloat64 ? 1.0 - 1e-10 : 1.0 - 1e-4;
  const torch::Tensor tiny = dot > near_one;
  const torch::Tensor theta = torch::where(tiny, torch::full_like(dot, 0.5), dot).acos();
  const torch::Tensor sin_theta = theta.sin();
  const torch::Tensor w0 = torch::where(tiny, 1.0 - t, ((1.0 - t) * theta).sin() / sin_theta);
  const torch::Tensor w1 = torch::where(tiny, t, (t * theta).sin() / sin_theta);
  const torch::Tensor q = w0 * q0 + w1 * q1;
  return q / q.norm(2, -1, true);
}

}  // namespace mdvae
