#include "denoise/observation_source.h"

#include <algorithm>

#include "common/error.h"
#include "io/npz.h"
#include "io/npz_rows.h"
#include "io/npz_select.h"
#include "io_torch/npy_tensor.h"
#include "motion/plausible_values.h"
#include "runtime/observation_arrays.h"

namespace mdvae {
namespace {

// A shape as LibTorch prints sizes ("[5, 3]"), so that a file's errors read as ReadObservation's.
std::string Sizes(const std::vector<int64_t>& shape) {
  std::string out = "[";
  for (size_t i = 0; i < shape.size(); ++i) out += (i > 0 ? ", " : "") + std::to_string(shape[i]);
  return out + "]";
}

}  // namespace

ObservationSource::ObservationSource(Observation whole, std::string where)
    : where_(std::move(where)), frames_(whole.num_frames()), fps_(whole.fps), whole_(std::move(whole)) {
  ValidateObservation(whole_, where_);
}

ObservationSource::~ObservationSource() = default;
ObservationSource::ObservationSource(ObservationSource&&) noexcept = default;
ObservationSource& ObservationSource::operator=(ObservationSource&&) noexcept = default;

ObservationSource ObservationSource::Open(const std::string& path) {
  ObservationSource s;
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
  if (shape.size() != 3 || shape[1] != kObservedJoints || shape[2] != 3) {
    throw MakeError(path, "joints must be [N,", kObservedJoints, ",3], got ", Sizes(shape));
  }
  if (s.joints_->dtype() == DType::kBool) throw MakeError(path, "joints must be numbers, got booleans");
  s.frames_ = shape[0];
  if (s.frames_ == 0) throw MakeError(path, "empty clip (0 frames)");
  if (has("mask")) {
    s.mask_ = std::make_unique<NpzRows>(path, "mask");
    const std::vector<int64_t>& m = s.mask_->shape();
    if (m.size() != 2 || m[0] != s.frames_ || m[1] != kObservedJoints) {
      throw MakeError(path, "mask must be [", s.frames_, ",", kObservedJoints, "], got ", Sizes(m));
    }
  }
  s.fps_ = ReadObservationFps(npz, path);
  s.whole_.fps = s.fps_;
  if (npz.Has("betas")) s.whole_.betas = npz.Tensor("betas").to(torch::kFloat64).reshape({-1});
  CheckBetasPlausible(s.whole_.betas, "betas", path);
  if (npz.Has("protocol")) s.whole_.protocol = npz.Get("protocol").text;
  return s;
}

Observation ObservationSource::Frames(int64_t begin, int64_t end) const {
  if (begin < 0 || end <= begin || end > frames_) {
    throw MakeError(where_, "frames [", begin, ", ", end, ") outside its ", frames_, " frames");
  }
  Observation out;
  if (!joints_) {
    out = whole_;
    out.joints = whole_.joints.slice(0, begin, end);
    out.mask = whole_.mask.slice(0, begin, end);
    out.gt_joints = out.gt_poses = out.gt_trans = out.gt_betas = torch::Tensor();  // never read by the denoiser
    return out;
  }
  out.fps = whole_.fps;
  out.betas = whole_.betas;
  out.protocol = whole_.protocol;
  out.joints = joints_->Read(begin, end).ToTensor().to(torch::kFloat64).contiguous();  // integer files too
  out.mask = mask_ ? mask_->Read(begin, end).ToTensor().to(torch::kFloat64).ne(0)
                   : torch::ones({end - begin, kObservedJoints}, torch::kBool);
  ValidateObservation(out, where_, begin);
  return out;
}

}  // namespace mdvae
