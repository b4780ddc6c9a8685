// How a denoised result is exported (runtime/result_export.h, denoise/export_fit.h): the
// options of every mode's export fit, LibTorch-free.
#pragma once

#include <string>

#include "bodyfit/body_joint_fit.h"

namespace mdvae {

// What a result is exported as (denoise/export_fit.h): the body parameters fitted to its fused
// joints, warm-started from the decoded ones, so that the written poses/trans (and every BVH
// made from them) carry the motion the result reports.
struct ExportFitOptions {
  bool enabled = true;  // false: the decoded parameters are written as they are
  // Weights of the fit's data term from the result's noise variance, w = m / (v + v0) with
  // v0 = (1 cm)^2 and m the mean of v + v0 (mean weight about 1). Off by default: measured on the
  // committed samples it changed the written motion's MPJPE by under 0.1 mm (docs/denoising.md).
  bool noise_variance_weights = false;
  // Betas re-estimated from the fused joints' bone lengths (denoise/internal/shape_from_joints.h), which
  // the denoising has freed of most of the noise; false: the result's, estimated from the noisy
  // observation. On the 4-cm sample the observation's estimate makes the bones 5-25 mm short
  // (hips 86 mm against 99, feet 95 against 118) and the written motion 26.9 mm off against the
  // fused joints' 22.4; re-estimated, 19.8 (docs/results/2026-12-17_export_fit_samples.md).
  bool betas_from_fused_joints = true;
  BodyJointFitOptions fit;

  void Validate(const std::string& where) const;
};

}  // namespace mdvae
