// What every denoising mode returns, and the .npz it is written as.
#pragma once

#include <torch/torch.h>

#include <cmath>
#include <string>

#include "motion/motion_sequence.h"

namespace mdvae {

struct DenoiseResult {
  torch::Tensor joints;          // [N,22,3] fused estimate, metres world
  torch::Tensor decoded_joints;  // [N,22,3] M_beta(decoded states), metres world
  torch::Tensor noise_variance;  // [N,22] E[v] averaged over x,y,z, m^2 (large = unreliable)
  torch::Tensor mask;            // [N,22] bool, the observation's (after PrepareObservation)
  // The SMPL parameters written (root_orient, pose_body, trans, betas): fitted to `joints`
  // (denoise/export_fit.h) unless the export fit is off, then the decoded ones.
  MotionSequence motion;
  MotionSequence decoded_motion;  // the decoder's parameters (poses from its rotations)
  torch::Tensor motion_joints;    // [N,22,3] forward kinematics of `motion`, metres world
  double fps = 30.0;             // the input's rate
  double runtime_s = NAN;        // wall seconds spent on the clip (set by the caller; key 'runtime_s')
};

// The output .npz (docs/denoising.md): AMASS keys poses/trans/betas/mocap_framerate of
// `motion`, plus joints, motion_joints, decoded_joints, decoded_poses/decoded_trans/decoded_betas (of
// `decoded_motion`), noise_variance, mask, fps (and runtime_s when set). Keys of fields not
// set are left out. Atomic.
void WriteDenoiseResult(const std::string& path, const DenoiseResult& result);
// The archive WriteDenoiseResult writes, in memory; `where` names it in errors.
Npz DenoiseResultNpz(const DenoiseResult& result, const std::string& where);

}  // namespace mdvae
