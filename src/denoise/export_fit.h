// What a denoising result is exported as. The decoder's parameters are not the result's
// motion: the fused joints (`joints`) come from fusing the decoded motion with the
// observation, and the decoder's rotations also miss its own joint slots. So the parameters
// every export writes (the .npz's poses/trans, `--bvh`, `--rig`, `export-bvh` of the result)
// are fitted to the fused joints (bodyfit/body_joint_fit.h), warm-started from the decoded
// parameters with every bone turned onto the fused joints (their twists kept, and the fit
// regularised toward them), on betas re-estimated from the fused joints' bone lengths
// (ExportFitOptions::betas_from_fused_joints).
#pragma once

#include "denoise/denoise_options.h"
#include "denoise/denoise_result.h"
#include "bodyfit/body_joint_fit.h"
#include "runtime/result_export.h"

namespace mdvae {

class BodyModel;

// Sets r->decoded_motion to the decoded parameters (r->motion as the mode left it), r->motion
// to the parameters fitted to r->joints (the decoded ones when options.enabled is false) and
// r->motion_joints to their forward kinematics. Hands and gender pass through; betas too
// unless re-estimated. A result
// already exported (decoded_motion set) is refitted from its decoded parameters. `summary`
// (may be null) gets the fit's summary (frames = 0 when disabled). `continuation` (may be
// null): the pieces of one long clip, exported in order (runtime/result_export.h).
void ExportDenoiseResult(const BodyModel& body, const ExportFitOptions& options, DenoiseResult* r,
                         BodyJointFitSummary* summary = nullptr, ExportContinuation* continuation = nullptr);

}  // namespace mdvae
