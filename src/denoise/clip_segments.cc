#include "denoise/clip_segments.h"

#include <algorithm>

#include "common/error.h"

namespace mdvae {
namespace {

torch::Tensor Frames(const torch::Tensor& t, int64_t begin, int64_t end) {
  return t.defined() && t.dim() > 0 ? t.slice(0, begin, end).clone() : t;
}

// Hands with a row per frame (not the empty or undefined ones of a joints-only result).
bool HasHandFrames(const MotionSequence& m) {
  return m.pose_hand.defined() && m.pose_hand.dim() == 2 && m.pose_hand.size(0) == m.num_frames();
}

MotionSequence SliceMotion(const MotionSequence& m, int64_t begin, int64_t end) {
  MotionSequence out = m;
  out.root_orient = Frames(m.root_orient, begin, end);
  out.pose_body = Frames(m.pose_body, begin, end);
  out.trans = Frames(m.trans, begin, end);
  if (HasHandFrames(m)) out.pose_hand = Frames(m.pose_hand, begin, end);
  return out;
}

// Concatenates field(part) over the parts, or leaves it undefined when the first has none.
template <typename Field>
torch::Tensor Cat(const std::vector<DenoiseResult>& parts, Field field) {
  if (!field(parts[0]).defined()) return torch::Tensor();
  std::vector<torch::Tensor> all;
  for (const auto& p : parts) all.push_back(field(p));
  return torch::cat(all);
}

MotionSequence CatMotion(const std::vector<DenoiseResult>& parts, MotionSequence DenoiseResult::*member) {
  MotionSequence out = parts[0].*member;
  out.root_orient = Cat(parts, [&](const DenoiseResult& r) { return (r.*member).root_orient; });
  out.pose_body = Cat(parts, [&](const DenoiseResult& r) { return (r.*member).pose_body; });
  out.trans = Cat(parts, [&](const DenoiseResult& r) { return (r.*member).trans; });
  if (HasHandFrames(parts[0].*member)) {
    out.pose_hand = Cat(parts, [&](const DenoiseResult& r) { return (r.*member).pose_hand; });
  }
  return out;
}

}  // namespace

DenoiseResult SliceDenoiseResult(const DenoiseResult& r, int64_t begin, int64_t end) {
  DenoiseResult out;
  out.joints = Frames(r.joints, begin, end);
  out.decoded_joints = Frames(r.decoded_joints, begin, end);
  out.noise_variance = Frames(r.noise_variance, begin, end);
  out.mask = Frames(r.mask, begin, end);
  out.motion = SliceMotion(r.motion, begin, end);
  out.decoded_motion = SliceMotion(r.decoded_motion, begin, end);
  out.motion_joints = Frames(r.motion_joints, begin, end);
  out.fps = r.fps;
  out.runtime_s = r.runtime_s;
  return out;
}

DenoiseResult ConcatDenoiseResults(const std::vector<DenoiseResult>& parts) {
  if (parts.empty()) throw Error("clip segments", "no segment results to join");
  if (parts.size() == 1) return parts[0];
  DenoiseResult out = parts[0];
  out.joints = Cat(parts, [](const DenoiseResult& r) { return r.joints; });
  out.decoded_joints = Cat(parts, [](const DenoiseResult& r) { return r.decoded_joints; });
  out.noise_variance = Cat(parts, [](const DenoiseResult& r) { return r.noise_variance; });
  out.mask = Cat(parts, [](const DenoiseResult& r) { return r.mask; });
  out.motion_joints = Cat(parts, [](const DenoiseResult& r) { return r.motion_joints; });
  out.motion = CatMotion(parts, &DenoiseResult::motion);
  out.decoded_motion = CatMotion(parts, &DenoiseResult::decoded_motion);
  return out;
}

}  // namespace mdvae
