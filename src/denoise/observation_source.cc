#include "denoise/observation_source.h"

#include "common/error.h"
#include "runtime/observation_rows.h"

namespace mdvae {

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
  s.rows_ = std::make_unique<ObservationRows>(ObservationRows::Open(path));
  s.frames_ = s.rows_->num_frames();
  s.fps_ = s.rows_->fps();
  return s;
}

Observation ObservationSource::Frames(int64_t begin, int64_t end) const {
  if (begin < 0 || end <= begin || end > frames_) {
    throw MakeError(where_, "frames [", begin, ", ", end, ") outside its ", frames_, " frames");
  }
  Observation out;
  if (!rows_) {
    out = whole_;
    out.joints = whole_.joints.slice(0, begin, end);
    out.mask = whole_.mask.slice(0, begin, end);
    out.gt_joints = out.gt_poses = out.gt_trans = out.gt_betas = torch::Tensor();  // never read by the denoiser
    return out;
  }
  ObservationArrays a = rows_->Frames(begin, end);  // checked as ReadObservation checks a file
  const int64_t n = a.frames;
  out.fps = a.fps;
  out.protocol = rows_->protocol();
  out.joints = torch::from_blob(a.joints.data(), {n, kObservedJoints, 3}, torch::kFloat64).clone();
  out.mask = torch::from_blob(a.mask.data(), {n, kObservedJoints}, torch::kInt8).ne(0);
  if (!a.betas.empty()) {
    out.betas = torch::from_blob(a.betas.data(), {static_cast<int64_t>(a.betas.size())}, torch::kFloat64).clone();
  }
  return out;
}

}  // namespace mdvae
