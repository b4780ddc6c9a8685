#include "eval/gaussian_smoother.h"

#include "common/error.h"
#include "motion/gap_fill.h"

namespace mdvae {
namespace {

// The baseline's own argument checks, so that its errors name it.
void CheckSmootherInput(const torch::Tensor& joints, const torch::Tensor& observed) {
  if (!joints.defined() || joints.dim() != 3 || joints.size(2) != 3) {
    throw MakeError("GaussianSmoothJoints", "joints must be [N,J,3], got ",
                    joints.defined() ? joints.sizes() : c10::IntArrayRef{});
  }
  if (observed.defined() && observed.sizes() != joints.sizes().slice(0, 2)) {
    throw MakeError("GaussianSmoothJoints", "mask must be ", joints.sizes().slice(0, 2), ", got ",
                    observed.sizes());
  }
}

}  // namespace

torch::Tensor GaussianSmoothJoints(const torch::Tensor& joints, const torch::Tensor& observed,
                                   const GaussianSmootherOptions& options) {
  if (!(options.sigma_frames > 0) || !(options.truncate > 0)) {
    throw MakeError("GaussianSmoothJoints", "sigma_frames and truncate must be > 0, got ",
                    options.sigma_frames, " and ", options.truncate);
  }
  CheckSmootherInput(joints, observed);
  return GaussianSmoothFrames(InterpolateMissingJoints(joints, observed), options.sigma_frames, options.truncate);
}

}  // namespace mdvae
