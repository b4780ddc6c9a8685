// MotionSequence: one AMASS-style clip (SMPL / SMPL-H parameters per frame),
// and reading / writing it from / to the .npz layouts AMASS users rely on.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>

#include "kernels/motion_arrays.h"

namespace mdvae {

class Npz;

// All tensors float64. World frame: z up, metres (AMASS).
struct MotionSequence {
  torch::Tensor root_orient;  // [N,3] axis-angle of the pelvis, world z-up
  torch::Tensor pose_body;    // [N,63] axis-angle of joints 1..21
  torch::Tensor pose_hand;    // [N,90] (SMPL-H) or [N,6] (SMPL joints 22,23) or undefined/empty
  torch::Tensor trans;        // [N,3] metres
  torch::Tensor betas;        // [B] (B may be 0)
  double fps = 0.0;
  std::string gender;         // "" when the file has none

  int64_t num_frames() const;
  // True when pose_hand is defined and has at least one column.
  bool has_hands() const;
};

// Reads an AMASS sequence. Accepts
//  - `poses` N x 72 (SMPL; columns 66..71 = joints 22,23 -> pose_hand N x 6) or
//    N x 156 (SMPL-H; pose_hand N x 90), or separate `root_orient` N x 3,
//    `pose_body` N x 63 and optional `pose_hand` N x 90 | N x 6 (HuMoR's processed sets);
//  - `trans` N x 3;
//  - `betas` of any length, 1-D, [1,B] (row 0) or [N,B] (the mean over rows: AMASS shape
//    is per subject, so rows agree and the mean is the robust choice); absent -> B = 0;
//  - `mocap_framerate`, `mocap_frame_rate` or `fps` (0-d float or int);
//  - `gender` as '<U', 'S' or a pickled str object (absent -> "");
//  - float32 or float64 (or integer) arrays, converted to float64.
// Throws mdvae::Error("<path>: <problem>") for a missing poses/trans/frame rate key, a pose
// width other than 72/156 (or 3/63/90|6 for separate keys), a frame-count mismatch,
// 0 frames, NaN/inf in poses or trans, or a non-positive frame rate.
MotionSequence ReadAmass(const std::string& path);

// Writes poses N x 156 (N x 72 when pose_hand is SMPL's N x 6; missing hands are zeros),
// trans, betas, gender, mocap_framerate, plus every array of `extra` (whose keys must not
// clash with those). Atomic (temporary file + rename). Throws if the sequence is invalid.
void WriteAmass(const std::string& path, const MotionSequence& seq, const Npz* extra = nullptr);
// The archive WriteAmass writes, in memory; `where` names it in errors.
Npz AmassNpz(const MotionSequence& seq, const Npz* extra, const std::string& where);

// Throws mdvae::Error("<where>: <problem>") unless every tensor has the documented shape
// for one frame count N >= 1, all values are finite and fps > 0.
void ValidateSequence(const MotionSequence& seq, const std::string& where);

// root_orient, pose_body, trans and betas as float64 arrays (undefined tensors give empty ones).
MotionArrays MotionArraysOf(const MotionSequence& seq);

// Frames [begin, end) of `seq` (views; betas, fps, gender shared).
MotionSequence SliceSequence(const MotionSequence& seq, int64_t begin, int64_t end);

// Axis-angle pose [N, num_joints, 3] for a body model's Forward: root, the 21 body joints,
// zeros for joints >= 22 (hand rotations never move joints 0..21). num_joints >= 22.
torch::Tensor BodyPose(const MotionSequence& seq, int64_t num_joints);

}  // namespace mdvae
