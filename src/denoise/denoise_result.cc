#include "denoise/denoise_result.h"

#include "eval/smpl_params.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {

void WriteDenoiseResult(const std::string& path, const DenoiseResult& r) {
  WriteNpz(path, DenoiseResultNpz(r, path));
}

Npz DenoiseResultNpz(const DenoiseResult& r, const std::string& path) {
  Npz extra;
  extra.Set("joints", r.joints.to(torch::kFloat64).contiguous());
  if (r.motion_joints.defined()) extra.Set("motion_joints", r.motion_joints.to(torch::kFloat64).contiguous());
  extra.Set("decoded_joints", r.decoded_joints.to(torch::kFloat64).contiguous());
  if (r.decoded_motion.root_orient.defined()) {
    // The AMASS layout of `poses` (eval/smpl_params.h reads them back with the prefix).
    const SmplParams decoded = ParamsFromSequence(r.decoded_motion);
    extra.Set("decoded_poses", decoded.poses.to(torch::kFloat64).contiguous());
    extra.Set("decoded_trans", decoded.trans.to(torch::kFloat64).contiguous());
    extra.Set("decoded_betas", decoded.betas.to(torch::kFloat64).contiguous());
  }
  extra.Set("noise_variance", r.noise_variance.to(torch::kFloat64).contiguous());
  extra.Set("mask", r.mask.to(torch::kUInt8).contiguous());
  extra.Set("fps", torch::tensor(r.fps, torch::kFloat64));
  // eval/eval_case.h reads it for the runtime-per-frame column.
  if (std::isfinite(r.runtime_s)) extra.Set("runtime_s", torch::tensor(r.runtime_s, torch::kFloat64));
  return AmassNpz(r.motion, &extra, path);
}

}  // namespace mdvae
