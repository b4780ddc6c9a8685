#include "runtime/result_arrays.h"

#include <algorithm>
#include <type_traits>

#include "common/error.h"
#include "io/npz.h"

namespace mdvae {
namespace {

constexpr int64_t kHandWidth = 90;  // SMPL-H hands, zero: poses are N x 156 as WriteAmass writes

NpyArray Scalar(double v) { return NpyArray::FromDoubles({}, {v}); }

NpyArray Poses(const MotionArrays& m, int64_t n) {
  std::vector<double> poses(static_cast<size_t>(n * (66 + kHandWidth)), 0.0);
  for (int64_t f = 0; f < n; ++f) {
    double* p = poses.data() + f * (66 + kHandWidth);
    std::copy_n(m.root_orient.data() + 3 * f, 3, p);
    std::copy_n(m.pose_body.data() + 63 * f, 63, p + 3);
  }
  return NpyArray::FromDoubles({n, 66 + kHandWidth}, poses);
}

}  // namespace

ResultArrays SliceResultArrays(const ResultArrays& r, int64_t begin, int64_t end) {
  if (begin < 0 || end < begin || end > r.frames) {
    throw MakeError("result", "frames [", begin, ", ", end, ") outside its ", r.frames, " frames");
  }
  // Per-frame arrays of `width` values a frame; an empty one (a field not set) stays empty.
  const auto rows = [&](const auto& v, int64_t width) {
    using V = std::decay_t<decltype(v)>;
    return v.empty() ? V{} : V(v.begin() + begin * width, v.begin() + end * width);
  };
  const auto motion = [&](const MotionArrays& m) {
    MotionArrays out = m;
    out.root_orient = rows(m.root_orient, 3);
    out.pose_body = rows(m.pose_body, 63);
    out.trans = rows(m.trans, 3);
    return out;
  };
  ResultArrays out;
  out.frames = end - begin;
  out.fps = r.fps;
  out.joints = rows(r.joints, 66);
  out.decoded_joints = rows(r.decoded_joints, 66);
  out.noise_variance = rows(r.noise_variance, 22);
  out.mask = rows(r.mask, 22);
  out.motion = motion(r.motion);
  out.decoded_motion = motion(r.decoded_motion);
  out.motion_joints = rows(r.motion_joints, 66);
  out.runtime_s = r.runtime_s;
  return out;
}

void WriteResultArrays(const std::string& path, const ResultArrays& r) { WriteNpz(path, ResultArraysNpz(r, path)); }

Npz ResultArraysNpz(const ResultArrays& r, const std::string& path) {
  const int64_t n = r.frames;
  // A result without body parameters (a live stream's joints) writes no parameter keys.
  if ((!r.motion.empty() && static_cast<int64_t>(r.motion.root_orient.size()) != 3 * n) ||
      static_cast<int64_t>(r.joints.size()) != 66 * n) {
    throw MakeError(path, "result of ", n, " frames has ", r.motion.root_orient.size() / 3, " poses and ",
                    r.joints.size() / 66, " joint frames");
  }
  Npz npz;
  if (!r.motion.empty()) {
    npz.Set("poses", Poses(r.motion, n));
    npz.Set("trans", NpyArray::FromDoubles({n, 3}, r.motion.trans));
    npz.Set("betas", NpyArray::FromDoubles({static_cast<int64_t>(r.motion.betas.size())}, r.motion.betas));
    npz.Set("gender", NpyArray::FromString(""));
    npz.Set("mocap_framerate", Scalar(r.fps));
  }
  npz.Set("joints", NpyArray::FromDoubles({n, 22, 3}, r.joints));
  if (!r.motion_joints.empty()) npz.Set("motion_joints", NpyArray::FromDoubles({n, 22, 3}, r.motion_joints));
  npz.Set("decoded_joints", NpyArray::FromDoubles({n, 22, 3}, r.decoded_joints));
  if (!r.decoded_motion.empty()) {
    npz.Set("decoded_poses", Poses(r.decoded_motion, n));
    npz.Set("decoded_trans", NpyArray::FromDoubles({n, 3}, r.decoded_motion.trans));
    npz.Set("decoded_betas",
            NpyArray::FromDoubles({static_cast<int64_t>(r.decoded_motion.betas.size())}, r.decoded_motion.betas));
  }
  npz.Set("noise_variance", NpyArray::FromDoubles({n, 22}, r.noise_variance));
  std::vector<uint8_t> mask(r.mask.begin(), r.mask.end());
  npz.Set("mask", NpyArray::FromBytes(DType::kUInt8, {n, 22}, mask.data()));
  npz.Set("fps", Scalar(r.fps));
  if (std::isfinite(r.runtime_s)) npz.Set("runtime_s", Scalar(r.runtime_s));
  return npz;
}

}  // namespace mdvae
