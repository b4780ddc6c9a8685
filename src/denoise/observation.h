// Noisy observations for the denoiser, and their .npz schema (docs/denoising.md), shared
// with `mdvae corrupt` (which writes it) and `mdvae denoise` (which reads it):
//   joints      [N,22,3] float   metres, world z up; NaN allowed where a joint is missing
//   mask        [N,22]   uint8/bool  1 = observed; optional (absent: every finite entry)
//   fps         0-d float        frame rate (also accepted: mocap_framerate)
//   betas       [B] float        optional observed body shape (e.g. from an image regressor)
//   gt_joints   [N,22,3]         optional ground truth (evaluation only; never read by the denoiser)
//   gt_poses [N,72|156], gt_trans [N,3], gt_betas [B]  optional ground-truth SMPL parameters
//   protocol    0-d unicode      optional, the corruption that produced the file
// An entry whose mask is 0 or whose value is not finite is "missing": PrepareObservation
// fills it (linear in time between the joint's observed frames either side, held at the
// clip's ends) before the IK and the networks see it, and the denoiser's data term ignores it.
#pragma once

#include <torch/torch.h>

#include <string>

namespace mdvae {

constexpr int64_t kObservedJoints = 22;

struct Observation {
  // [N,22,3] metres world (may hold NaN before PrepareObservation); float64 as read, float32
  // accepted (PrepareObservation copies it to float64 before anything reads it)
  torch::Tensor joints;
  torch::Tensor mask;    // [N,22] bool (any dtype accepted: nonzero = observed)
  double fps = 30.0;
  torch::Tensor betas;      // [B] float64 observed shape, or undefined
  torch::Tensor gt_joints;  // optional, passed through
  torch::Tensor gt_poses, gt_trans, gt_betas;  // optional, passed through
  std::string protocol;
  int64_t num_frames() const { return joints.defined() ? joints.size(0) : 0; }
};

// Throws mdvae::Error("<path>: ...") for a missing key, joints not [N,22,3], N = 0, a mask of
// another shape, or a non-positive frame rate.
Observation ReadObservation(const std::string& path);
// The checks ReadObservation makes of a file, for an Observation made in memory (Denoise runs
// them on every observation it is given, so a caller that builds one, e.g. the Python module,
// gets the messages a file gets): throws mdvae::Error("<where>: ...") for joints not
// [N,22,3] or not float32/float64, N = 0, a coordinate beyond reach
// (motion/plausible_values.h), a mask not [N,22], a frame rate not finite and > 0, or
// implausible betas. first_frame: the number of obs's first frame in the clip it was read
// from (denoise/observation_source.h), which a coordinate's message names.
void ValidateObservation(const Observation& obs, const std::string& where, int64_t first_frame = 0);
// Atomic; writes every defined field (mask as uint8).
void WriteObservation(const std::string& path, const Observation& obs);

// The mask ANDed with "finite", and every missing entry replaced by the same joint at the
// nearest observed frame (ties: the earlier frame). Throws "<where>: no observed joint in
// N frames" when nothing is observed. A joint never observed in the clip is not an error: it
// is filled with the mean of the frame's other joints (its data term stays off).
Observation PrepareObservation(const Observation& obs, const std::string& where);

}  // namespace mdvae
