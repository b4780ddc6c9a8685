#include "filters/internal/joint_tracks.h"

#include <cmath>

#include "common/error.h"
#include "motion/gap_fill.h"

namespace mdvae::internal {

torch::Tensor CheckedObservedMask(const torch::Tensor& joints, const torch::Tensor& observed, const std::string& who) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(2) != 3 || joints.size(0) < 1) {
    throw MakeError(who, "joints must be [N>=1,J,3], got ", joints.defined() ? joints.sizes() : c10::IntArrayRef{});
  }
  const torch::Tensor finite = torch::isfinite(joints).all(2);
  if (!observed.defined()) return finite;
  if (observed.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError(who, "mask must be ", joints.sizes().slice(0, 2), ", got ", observed.sizes());
  }
  return observed.to(torch::kBool).logical_and(finite);
}

torch::Tensor FilterTracks(const torch::Tensor& joints, const torch::Tensor& mask, const TrackFilter& filter) {
  const torch::Tensor in = joints.to(torch::kFloat64).contiguous();
  const torch::Tensor m = mask.to(torch::kBool).contiguous();
  const int64_t n = in.size(0), points = in.size(1);
  torch::Tensor out = torch::full_like(in, NAN);
  const double* src = in.data_ptr<double>();
  const bool* seen = m.data_ptr<bool>();
  double* dst = out.data_ptr<double>();
  std::vector<double> values(n), filtered(n);
  std::vector<bool> observed(n);
  for (int64_t j = 0; j < points; ++j) {
    bool any = false;
    for (int64_t t = 0; t < n; ++t) any = any || seen[t * points + j];
    if (!any) continue;
    for (int64_t c = 0; c < 3; ++c) {
      for (int64_t t = 0; t < n; ++t) {
        observed[t] = seen[t * points + j];
        values[t] = observed[t] ? src[(t * points + j) * 3 + c] : NAN;
      }
      filter(values, observed, &filtered);
      for (int64_t t = 0; t < n; ++t) dst[(t * points + j) * 3 + c] = filtered[t];
    }
  }
  return out;
}

torch::Tensor FilterFilledTracks(const torch::Tensor& joints, const torch::Tensor& mask,
                                 const std::function<std::vector<double>(const std::vector<double>&)>& filter) {
  const torch::Tensor filled = InterpolateMissingJoints(joints, mask);
  // After the fill every entry of a joint observed somewhere is finite.
  return FilterTracks(filled, torch::isfinite(filled).all(2),
                      [&](const std::vector<double>& values, const std::vector<bool>&, std::vector<double>* out) {
                        *out = filter(values);
                      });
}

}  // namespace mdvae::internal
