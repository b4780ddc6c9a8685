#include "runtime/observation_rows.h"

#include <algorithm>

#include "common/error.h"
#include "io/npz.h"
#include "io/npz_rows.h"
#include "io/npz_select.h"
#include "kernels/plausible_values.h"

namespace mdvae {
namespace {

constexpr int64_t kRowsJoints = 22;

// A shape as LibTorch prints sizes ("[5, 3]"), so that a file's errors read as ReadObservation's.
std::string Sizes(const std::vector<int64_t>& shape) {
  std::string out = "[";
  for (size_t i = 0; i < shape.size(); ++i) out += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  return out + "]";
}

}  // namespace

ObservationRows::ObservationRows(ObservationArrays whole, std::string where)
    : where_(std::move(where)), frames_(whole.frames), clip_(std::move(whole)) {}

ObservationRows::~ObservationRows() = default;
ObservationRows::ObservationRows(ObservationRows&&) noexcept = default;
ObservationRows& ObservationRows::operator=(ObservationRows&&) noexcept = default;

ObservationRows ObservationRows::Open(const std::string& path) {
  ObservationRows s;
  s.where_ = path;
  // The clip-wide keys only: the frames are read range by range, ground truth never.
  NpzReadOptions read;
  read.wanted = [](const std::string& key) { return key == "fps" || key == "mocap_framerate" || key == "mocap_frame_rate" ||
                                                    key == "betas" || key == "protocol"; };
  read.map_lazily = true;
  std::vector<std::string> others;
  const Npz npz = ReadNpzSelected(path, read, &others);
  const auto has = [&](const std::string& key) { return std::find(others.begin(), others.end(), key) != others.end(); };
  if (!has("joints")) throw Error(path, "missing key 'joints'");
  s.joints_ = std::make_unique<NpzRows>(path, "joints");
  const std::vector<int64_t>& shape = s.joints_->shape();
  if (shape.size() != 3 || shape[1] != kRowsJoints || shape[2] != 3) {
    throw MakeError(path, "joints must be [N,", kRowsJoints, ",3], got ", Sizes(shape));
  }
  if (s.joints_->dtype() == DType::kBool) throw MakeError(path, "joints must be numbers, got booleans");
  s.frames_ = shape[0];
  if (s.frames_ == 0) throw MakeError(path, "empty clip (0 frames)");
  if (has("mask")) {
    s.mask_ = std::make_unique<NpzRows>(path, "mask");
    const std::vector<int64_t>& m = s.mask_->shape();
    if (m.size() != 2 || m[0] != s.frames_ || m[1] != kRowsJoints) {
      throw MakeError(path, "mask must be [", s.frames_, ",", kRowsJoints, "], got ", Sizes(m));
    }
  }
  s.clip_.fps = ReadObservationFps(npz, path);
  if (npz.Has("betas")) {
    s.clip_.betas = npz.Numeric("betas").ToDoubles(path);
    CheckBetasPlausible(s.clip_.betas.data(), static_cast<int64_t>(s.clip_.betas.size()), "betas", path);
  }
  if (npz.Has("protocol")) s.protocol_ = npz.Get("protocol").text;
  return s;
}

ObservationArrays ObservationRows::Frames(int64_t begin, int64_t end) const {
  if (begin < 0 || end <= begin || end > frames_) {
    throw MakeError(where_, "frames [", begin, ", ", end, ") outside its ", frames_, " frames");
  }
  ObservationArrays out;
  out.frames = end - begin;
  out.fps = clip_.fps;
  out.betas = clip_.betas;
  constexpr int64_t kPerFrame = kRowsJoints * 3;
  if (!joints_) {
    out.joints.assign(clip_.joints.begin() + begin * kPerFrame, clip_.joints.begin() + end * kPerFrame);
    out.mask.assign(clip_.mask.begin() + begin * kRowsJoints, clip_.mask.begin() + end * kRowsJoints);
    return out;
  }
  out.joints = joints_->Read(begin, end).ToDoubles(where_);  // integer files too
  CheckCoordinatesWithinReach(out.joints.data(), out.frames, kPerFrame, "joints", where_, begin);
  if (mask_) {
    const std::vector<double> m = mask_->Read(begin, end).ToDoubles(where_);
    out.mask.resize(m.size());
    for (size_t i = 0; i < m.size(); ++i) out.mask[i] = m[i] != 0;
  } else {
    out.mask.assign(static_cast<size_t>(out.frames * kRowsJoints), 1);
  }
  return out;
}

}  // namespace mdvae
