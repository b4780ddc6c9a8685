#include "motion/resample.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/error.h"
#include "geometry/rotations.h"
#include "kernels/resample_grid.h"

namespace mdvae {
namespace {

// Input coordinates of the output frames: s_k = k * fps / target_fps.
struct SampleGrid {
  torch::Tensor lo;     // [M] int64, floor(s)
  torch::Tensor hi;     // [M] int64, min(lo + 1, N - 1)
  torch::Tensor alpha;  // [M] float64, s - lo (exactly 0 on input frames)
};

// The grid of resample.h's contract.
SampleGrid MakeGrid(int64_t num_frames, double fps, double target_fps, int64_t n_out = -1) {
  const ResampleGrid r = MakeResampleGrid(num_frames, fps, target_fps, n_out);
  const int64_t m = r.size();
  SampleGrid g;
  g.lo = torch::tensor(r.lo, torch::kInt64).reshape({m});
  g.hi = torch::tensor(r.hi, torch::kInt64).reshape({m});
  g.alpha = torch::tensor(r.alpha, torch::kFloat64).reshape({m});
  return g;
}

// Axis-angle [N, 3*J] -> [M, 3*J] by shortest-path slerp per joint; exact copies where alpha = 0.
torch::Tensor ResampleRotations(const torch::Tensor& aa, const SampleGrid& g) {
  const int64_t n = aa.size(0);
  const int64_t joints = aa.size(1) / 3;
  const torch::Tensor q = AxisAngleToQuaternion(aa.reshape({n, joints, 3}));
  const torch::Tensor q0 = q.index_select(0, g.lo);
  const torch::Tensor q1 = q.index_select(0, g.hi);
  const torch::Tensor t = g.alpha.to(q.scalar_type()).reshape({-1, 1, 1}).expand({-1, joints, 1});
  const int64_t m = g.lo.size(0);
  torch::Tensor out = QuaternionToAxisAngle(QuaternionSlerp(q0, q1, t)).reshape({m, joints * 3});
  const torch::Tensor exact = (g.alpha == 0).reshape({m, 1});
  return torch::where(exact, aa.index_select(0, g.lo), out).contiguous();
}

torch::Tensor ResampleLinear(const torch::Tensor& x, const SampleGrid& g) {
  std::vector<int64_t> shape(static_cast<size_t>(x.dim()), 1);
  shape[0] = g.lo.size(0);
  const torch::Tensor a = g.alpha.to(x.scalar_type()).view(shape);
  const torch::Tensor x0 = x.index_select(0, g.lo);
  const torch::Tensor x1 = x.index_select(0, g.hi);
  return torch::where(a == 0, x0, x0 + a * (x1 - x0)).contiguous();
}

}  // namespace

torch::Tensor ResampleLinear(const torch::Tensor& values, double src_fps, double dst_fps, int64_t n_out) {
  const int64_t n = values.size(0);
  if (std::abs(src_fps - dst_fps) < 1e-9 && (n_out < 0 || n_out == n)) return values;
  return ResampleLinear(values, MakeGrid(n, src_fps, dst_fps, n_out));
}

MotionSequence ResampleSequence(const MotionSequence& seq, double target_fps) {
  if (!std::isfinite(target_fps) || target_fps <= 0.0) {
    throw MakeError("target_fps", "must be positive, got ", target_fps);
  }
  ValidateSequence(seq, "sequence");
  const SampleGrid grid = MakeGrid(seq.num_frames(), seq.fps, target_fps);
  MotionSequence out;
  out.root_orient = ResampleRotations(seq.root_orient, grid);
  out.pose_body = ResampleRotations(seq.pose_body, grid);
  if (seq.has_hands()) out.pose_hand = ResampleRotations(seq.pose_hand, grid);
  out.trans = ResampleLinear(seq.trans, grid);
  out.betas = seq.betas;
  out.gender = seq.gender;
  out.fps = target_fps;
  return out;
}

}  // namespace mdvae
