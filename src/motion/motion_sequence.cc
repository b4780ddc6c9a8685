#include "motion/motion_sequence.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "common/error.h"
#include "motion/plausible_values.h"
#include "geometry/shape_string.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

constexpr int64_t kRootWidth = 3;
constexpr int64_t kBodyWidth = 63;          // joints 1..21
constexpr int64_t kSmplHandWidth = 6;       // SMPL joints 22, 23
constexpr int64_t kSmplhHandWidth = 90;     // SMPL-H 2 x 15 hand joints
constexpr int64_t kSmplPoseWidth = 72;
constexpr int64_t kSmplhPoseWidth = 156;

// Numeric array of `key` as float64; throws naming the file for text arrays.
torch::Tensor NumericTensor(const Npz& npz, const std::string& key, const std::string& path) {
  const NpyArray& a = npz.Get(key);
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    throw MakeError(path, "'", key, "' is text, expected numbers");
  }
  return a.ToTensor().to(torch::kFloat64).contiguous();
}

// A 2-D [N, width] array; width == 0 accepts any width.
torch::Tensor Matrix(const Npz& npz, const std::string& key, const std::string& path) {
  torch::Tensor t = NumericTensor(npz, key, path);
  if (t.dim() != 2) throw MakeError(path, "'", key, "' must be 2-D, got shape ", ShapeString(t));
  return t;
}

void CheckFinite(const torch::Tensor& t, const std::string& name, const std::string& where) {
  if (!t.defined() || t.numel() == 0) return;
  torch::Tensor bad = torch::logical_not(torch::isfinite(t));
  if (bad.any().item<bool>()) {
    const int64_t flat = bad.reshape({-1}).nonzero()[0][0].item<int64_t>();
    const int64_t frame = t.dim() >= 2 ? flat / (t.numel() / t.size(0)) : flat;
    throw MakeError(where, "non-finite value in '", name, "' at frame ", frame);
  }
}

void CheckFrames(const torch::Tensor& t, const std::string& name, int64_t n, int64_t width,
                 const std::string& where) {
  if (!t.defined()) throw MakeError(where, "missing '", name, "'");
  if (t.dim() != 2 || t.size(0) != n || t.size(1) != width) {
    throw MakeError(where, "'", name, "' has shape ", ShapeString(t), ", expected [", n, ",",
                    width, "]");
  }
}

double ReadFrameRate(const Npz& npz, const std::string& path) {
  for (const char* key : {"mocap_framerate", "mocap_frame_rate", "fps"}) {
    if (!npz.Has(key)) continue;
    const double fps = npz.Get(key).ScalarAsDouble(path + ": '" + key + "'");
    if (!std::isfinite(fps) || fps <= 0.0) {
      throw MakeError(path, "frame rate '", key, "' must be positive, got ", fps);
    }
    return fps;
  }
  throw MakeError(path, "missing frame rate (no 'mocap_framerate', 'mocap_frame_rate' or 'fps')");
}

// Strips the NUL padding of 'S' arrays and surrounding blanks.
std::string CleanText(std::string s) {
  const size_t end = s.find_last_not_of(std::string(" \t\r\n\0", 5));
  s.erase(end == std::string::npos ? 0 : end + 1);
  const size_t begin = s.find_first_not_of(" \t\r\n");
  return begin == std::string::npos ? "" : s.substr(begin);
}

torch::Tensor ReadBetas(const Npz& npz, const std::string& path, int64_t num_frames) {
  if (!npz.Has("betas")) return torch::zeros({0}, torch::kFloat64);
  torch::Tensor b = NumericTensor(npz, "betas", path);
  if (b.dim() == 0) b = b.reshape({1});
  if (b.dim() == 2) {
    // [1,B] -> row 0; [N,B] -> mean over frames (per-subject shape; rows normally agree).
    b = b.size(0) == 1 ? b[0] : b.mean(0);
  }
  if (b.dim() != 1) throw MakeError(path, "'betas' must be 1-D or 2-D, got shape ", ShapeString(b));
  CheckFinite(b, "betas", path);
  return b.contiguous();
}

NpyArray ScalarFloat64(double value) {
  NpyArray a;
  a.dtype = DType::kFloat64;
  a.shape = {};
  a.data.resize(sizeof(double));
  std::memcpy(a.data.data(), &value, sizeof(double));  // little-endian hosts only (x86/ARM)
  return a;
}

}  // namespace

int64_t MotionSequence::num_frames() const { return root_orient.defined() ? root_orient.size(0) : 0; }

bool MotionSequence::has_hands() const { return pose_hand.defined() && pose_hand.numel() > 0; }

MotionSequence ReadAmass(const std::string& path) {
  const Npz npz = ReadNpz(path);
  MotionSequence seq;
  if (npz.Has("poses")) {
    const torch::Tensor poses = Matrix(npz, "poses", path);
    const int64_t width = poses.size(1);
    if (width != kSmplPoseWidth && width != kSmplhPoseWidth) {
      throw MakeError(path, "'poses' has ", width, " columns, expected 72 (SMPL) or 156 (SMPL-H)");
    }
    seq.root_orient = poses.narrow(1, 0, kRootWidth).contiguous();
    seq.pose_body = poses.narrow(1, kRootWidth, kBodyWidth).contiguous();
    seq.pose_hand = poses.narrow(1, kRootWidth + kBodyWidth, width - kRootWidth - kBodyWidth)
                        .contiguous();
  } else if (npz.Has("root_orient") || npz.Has("pose_body")) {
    if (!npz.Has("root_orient") || !npz.Has("pose_body")) {
      throw MakeError(path, "has only one of 'root_orient' and 'pose_body'");
    }
    seq.root_orient = Matrix(npz, "root_orient", path);
    seq.pose_body = Matrix(npz, "pose_body", path);
    if (seq.root_orient.size(1) != kRootWidth) {
      throw MakeError(path, "'root_orient' has ", seq.root_orient.size(1), " columns, expected 3");
    }
    if (seq.pose_body.size(1) != kBodyWidth) {
      throw MakeError(path, "'pose_body' has ", seq.pose_body.size(1), " columns, expected 63");
    }
    if (seq.pose_body.size(0) != seq.root_orient.size(0)) {
      throw MakeError(path, "'pose_body' has ", seq.pose_body.size(0), " frames but 'root_orient' has ",
                      seq.root_orient.size(0));
    }
    if (npz.Has("pose_hand")) {
      seq.pose_hand = Matrix(npz, "pose_hand", path);
      const int64_t w = seq.pose_hand.size(1);
      if (w != kSmplhHandWidth && w != kSmplHandWidth) {
        throw MakeError(path, "'pose_hand' has ", w, " columns, expected 90 (SMPL-H) or 6 (SMPL)");
      }
      if (seq.pose_hand.size(0) != seq.root_orient.size(0)) {
        throw MakeError(path, "'pose_hand' has ", seq.pose_hand.size(0),
                        " frames but 'root_orient' has ", seq.root_orient.size(0));
      }
    }
  } else {
    throw MakeError(path, "missing poses (no 'poses', nor 'root_orient' and 'pose_body')");
  }
  const int64_t n = seq.root_orient.size(0);
  if (n == 0) throw MakeError(path, "the sequence has 0 frames");

  if (!npz.Has("trans")) throw MakeError(path, "missing key 'trans'");
  seq.trans = Matrix(npz, "trans", path);
  if (seq.trans.size(1) != 3) throw MakeError(path, "'trans' has ", seq.trans.size(1), " columns, expected 3");
  if (seq.trans.size(0) != n) {
    throw MakeError(path, "'trans' has ", seq.trans.size(0), " frames but the poses have ", n);
  }
  CheckFinite(seq.root_orient, npz.Has("poses") ? "poses" : "root_orient", path);
  CheckFinite(seq.pose_body, npz.Has("poses") ? "poses" : "pose_body", path);
  CheckFinite(seq.pose_hand, npz.Has("poses") ? "poses" : "pose_hand", path);
  CheckFinite(seq.trans, "trans", path);
  CheckCoordinatesWithinReach(seq.trans, "trans", path);

  seq.betas = ReadBetas(npz, path, n);
  CheckBetasPlausible(seq.betas, "betas", path);
  seq.fps = ReadFrameRate(npz, path);
  if (npz.Has("gender")) seq.gender = CleanText(npz.Get("gender").text);
  return seq;
}

void ValidateSequence(const MotionSequence& seq, const std::string& where) {
  if (!seq.root_orient.defined()) throw MakeError(where, "missing 'root_orient'");
  const int64_t n = seq.root_orient.dim() == 2 ? seq.root_orient.size(0) : -1;
  if (n == 0) throw MakeError(where, "the sequence has 0 frames");
  CheckFrames(seq.root_orient, "root_orient", n, kRootWidth, where);
  CheckFrames(seq.pose_body, "pose_body", n, kBodyWidth, where);
  CheckFrames(seq.trans, "trans", n, 3, where);
  if (seq.has_hands()) {
    const int64_t w = seq.pose_hand.dim() == 2 ? seq.pose_hand.size(1) : -1;
    CheckFrames(seq.pose_hand, "pose_hand", n, w == kSmplHandWidth ? kSmplHandWidth : kSmplhHandWidth,
                where);
  }
  if (seq.betas.defined() && seq.betas.dim() != 1) {
    throw MakeError(where, "'betas' must be 1-D, got shape ", ShapeString(seq.betas));
  }
  if (!std::isfinite(seq.fps) || seq.fps <= 0.0) {
    throw MakeError(where, "frame rate must be positive, got ", seq.fps);
  }
  CheckFinite(seq.root_orient, "root_orient", where);
  CheckFinite(seq.pose_body, "pose_body", where);
  CheckFinite(seq.pose_hand, "pose_hand", where);
  CheckFinite(seq.trans, "trans", where);
}

void WriteAmass(const std::string& path, const MotionSequence& seq, const Npz* extra) {
  WriteNpz(path, AmassNpz(seq, extra, path));
}

Npz AmassNpz(const MotionSequence& seq, const Npz* extra, const std::string& path) {
  ValidateSequence(seq, path);
  const int64_t n = seq.num_frames();
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  // SMPL-width hands (N x 6) give poses N x 72; SMPL-H or none (zeros) give N x 156.
  const torch::Tensor hands = seq.has_hands() ? seq.pose_hand.to(torch::kFloat64)
                                              : torch::zeros({n, kSmplhHandWidth}, f64);
  const torch::Tensor poses =
      torch::cat({seq.root_orient.to(torch::kFloat64), seq.pose_body.to(torch::kFloat64), hands}, 1)
          .contiguous();

  Npz out;
  out.Set("poses", poses);
  out.Set("trans", seq.trans.to(torch::kFloat64).contiguous());
  out.Set("betas", seq.betas.defined() ? seq.betas.to(torch::kFloat64).contiguous()
                                       : torch::zeros({0}, f64));
  out.Set("gender", NpyArray::FromString(seq.gender));
  out.Set("mocap_framerate", ScalarFloat64(seq.fps));
  if (extra != nullptr) {
    for (const std::string& key : extra->Keys()) {
      if (out.Has(key)) throw MakeError(path, "extra array '", key, "' clashes with a sequence key");
      out.Set(key, extra->Get(key));
    }
  }
  return out;
}

MotionSequence SliceSequence(const MotionSequence& seq, int64_t begin, int64_t end) {
  MotionSequence out = seq;
  const int64_t len = end - begin;
  out.root_orient = seq.root_orient.narrow(0, begin, len);
  out.pose_body = seq.pose_body.narrow(0, begin, len);
  out.trans = seq.trans.narrow(0, begin, len);
  if (seq.has_hands()) out.pose_hand = seq.pose_hand.narrow(0, begin, len);
  return out;
}

torch::Tensor BodyPose(const MotionSequence& seq, int64_t num_joints) {
  const int64_t n = seq.num_frames();
  if (num_joints < 22) throw MakeError("body model", "has ", num_joints, " joints, need at least 22");
  torch::Tensor pose = torch::zeros({n, num_joints, 3}, seq.root_orient.options());
  pose.select(1, 0).copy_(seq.root_orient);
  pose.narrow(1, 1, 21).copy_(seq.pose_body.reshape({n, 21, 3}));
  return pose;
}

MotionArrays MotionArraysOf(const MotionSequence& seq) {
  const auto values = [](const torch::Tensor& t) {
    if (!t.defined()) return std::vector<double>();
    const torch::Tensor c = t.to(torch::kFloat64).contiguous();
    return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
  };
  MotionArrays m;
  m.root_orient = values(seq.root_orient);
  m.pose_body = values(seq.pose_body);
  m.trans = values(seq.trans);
  m.betas = values(seq.betas);
  return m;
}

}  // namespace mdvae
