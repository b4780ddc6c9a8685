// SmplParams: the per-frame SMPL-family parameters an evaluation scores through the
// body model (ground truth, decoded predictions, pose-params observations), and the
// joints / vertices M_beta gives for them.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

namespace mdvae {

class BodyModel;
class Npz;
struct MotionSequence;

struct SmplParams {
  torch::Tensor poses;  // [N,3K], K >= 22: root then body joints (axis-angle); float64
  torch::Tensor trans;  // [N,3] metres
  torch::Tensor betas;  // [B] (B may be 0)
  bool defined() const { return poses.defined(); }
  int64_t num_frames() const { return poses.defined() ? poses.size(0) : 0; }
};

// poses [N,72|156] (root, 21 body joints, hands or zeros) from a sequence.
SmplParams ParamsFromSequence(const MotionSequence& seq);

// Reads `<prefix>poses` [N,3K] (K >= 22) or `<prefix>root_orient` + `<prefix>pose_body`,
// `<prefix>trans` [N,3] and optional `<prefix>betas` ([B], [1,B] or [N,B] -> row mean).
// Returns undefined params when the pose keys are absent; throws
// mdvae::Error("<file>: ...") for bad shapes or a missing trans.
SmplParams ReadSmplParams(const Npz& npz, const std::string& prefix = "");

// Joints 0..21 [N,22,3] (float64, metres) of the body model for `params`; only the
// root and the 21 body joints are posed (hand rotations are zeroed so that GT and
// prediction meshes are compared on the same footing). betas beyond the model's
// num_betas are dropped. When `vertices` is given it receives [N,V,3] float64.
// Frames are evaluated in chunks to bound memory.
torch::Tensor PosedJoints(const SmplParams& params, const BodyModel& body,
                          torch::Tensor* vertices = nullptr);

}  // namespace mdvae
