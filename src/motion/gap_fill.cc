#include "motion/gap_fill.h"

#include <cmath>

#include "common/error.h"

namespace mdvae {

torch::Tensor InterpolateMissingJoints(const torch::Tensor& joints, const torch::Tensor& observed) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(2) != 3) {
    throw MakeError("InterpolateMissingJoints", "joints must be [N,J,3], got ",
                    joints.defined() ? joints.sizes() : c10::IntArrayRef{});
  }
  auto mask = torch::isfinite(joints).all(-1);
  if (observed.defined()) {
    if (observed.sizes() != mask.sizes()) {
      throw MakeError("InterpolateMissingJoints", "mask must be ", mask.sizes(), ", got ", observed.sizes());
    }
    mask = mask.logical_and(observed.to(torch::kBool));
  }
  mask = mask.contiguous();
  auto out = joints.to(torch::kFloat64).contiguous().clone();
  FillGapsLinear(out.data_ptr<double>(), mask.data_ptr<bool>(), out.size(0), out.size(1));
  return out;
}

}  // namespace mdvae
