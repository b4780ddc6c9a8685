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
void ExportResultArrays(const RestJointBasis& basis, const BodySkeleton& skeleton, const ExportFitOptions& options,
                        ResultArrays* r, BodyJointFitSummary* summary = nullptr);

}  // namespace mdvae
