#include "denoise/temporal_fusion.h"

#include "common/error.h"

namespace mdvae {
namespace {

constexpr const char* kWhere = "TemporalFusion";

void CheckShapes(const torch::Tensor& decoded, const torch::Tensor& observed, const torch::Tensor& mask,
                 const torch::Tensor& noise_variance) {
  if (!decoded.defined() || decoded.dim() != 3 || decoded.size(2) != 3) {
    throw MakeError(kWhere, "decoded must be [N,J,3], got ", decoded.defined() ? decoded.sizes() : c10::IntArrayRef{});
  }
  if (!observed.defined() || observed.sizes() != decoded.sizes()) {
    throw MakeError(kWhere, "observed must be ", decoded.sizes(), ", got ",
                    observed.defined() ? observed.sizes() : c10::IntArrayRef{});
  }
  for (const auto* t : {&mask, &noise_variance}) {
    if (!t->defined() || t->dim() != 2 || t->size(0) != decoded.size(0) || t->size(1) != decoded.size(1)) {
      throw MakeError(kWhere, "mask and noise_variance must be [", decoded.size(0), ",", decoded.size(1), "], got ",
                      t->defined() ? t->sizes() : c10::IntArrayRef{});
    }
  }
}

}  // namespace

torch::Tensor TemporalFusion(const torch::Tensor& decoded, const torch::Tensor& observed, const torch::Tensor& mask,
                             const torch::Tensor& noise_variance, const TemporalFusionOptions& options) {
  CheckTemporalFusionOptions(options);
  CheckShapes(decoded, observed, mask, noise_variance);
  const int64_t n = decoded.size(0), joints = decoded.size(1);
  const auto d = decoded.to(torch::kFloat64).contiguous();
  const auto y = observed.to(torch::kFloat64).contiguous();
  const auto m = mask.to(torch::kFloat64).contiguous();
  const auto v = noise_variance.to(torch::kFloat64).contiguous();
  auto out = torch::empty({n, joints, 3}, torch::kFloat64);
  TemporalFusionFrames(d.data_ptr<double>(), y.data_ptr<double>(), m.data_ptr<double>(), v.data_ptr<double>(), n,
                       joints, options, out.data_ptr<double>());
  return out;
}

}  // namespace mdvae
