// The export of a denoised result (why: denoise/export_fit.h): the body parameters every
// export writes fitted to the result's fused joints (bodyfit/body_joint_fit.h, Ceres), warm
// started from the decoded ones, on betas re-estimated from the fused joints' bone lengths.
// On arrays; denoise/export_fit.cc's ExportDenoiseResult runs it on a DenoiseResult.
#pragma once

#include "bodyfit/body_joint_fit.h"
#include "bodyfit/body_skeleton.h"
#include "kernels/rest_joints.h"
#include "runtime/export_fit_options.h"
#include "runtime/result_arrays.h"

namespace mdvae {

// Sets r->decoded_motion to the decoded parameters (r->motion as the assembly left it, unless
// already set: a result exported before is refitted from its decoded parameters), r->motion to
// the parameters fitted to r->joints (the decoded ones when options.enabled is false) and
// r->motion_joints to their forward kinematics. basis: the body's first 22 joints (the betas
// refit); skeleton: its fit skeleton. `summary` (may be null) gets the fit's summary.
//
// `continuation` (may be null) exports a long clip piece by piece (denoise/denoise.h,
// DenoiseInPieces): the first piece's betas and mean noise variance are kept for the rest
// (so the clip has one shape and one weighting, fixed before its first frames are written),
// and each later piece is fitted with the previous piece's last frame ahead of its own, at
// that frame's written parameters, so that the 2 pi unwrapping and twist continuity run on
// across the seam; that frame is dropped again.
struct ExportContinuation {
  bool started = false;
  std::vector<double> betas;
  double variance_mean = 0;          // of v + (1 cm)^2 over the first piece
  std::vector<double> last_joints;   // [kFitJoints*3] the previous piece's last fused frame
  std::vector<double> last_variance;  // [kFitJoints] its noise variance (empty: none)
  FrameParams last_written{};        // its written parameters
};
void ExportResultArrays(const RestJointBasis& basis, const BodySkeleton& skeleton, const ExportFitOptions& options,
                        ResultArrays* r, BodyJointFitSummary* summary = nullptr,
                        ExportContinuation* continuation = nullptr);

}  // namespace mdvae
