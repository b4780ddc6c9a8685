// Eq. 11 extended over time: the final estimate of a whole clip from its decoded motion, the
// observation and the predicted noise variance.
//
// Eq. 11 fuses frame by frame, so the fused joints keep sigma_x^2 / (v + sigma_x^2) of the
// observation's jitter (about a third at the shipped settings), and the decoded motion alone
// is off by a slowly varying error (root drift, pose bias over a window) plus some jitter of its
// own. Here the correction r_t = x_t - S_d(d)_t of the (optionally smoothed) decoded motion is
// estimated from the residuals y_u - S_d(d)_u of neighbouring frames instead of frame t alone:
// a local weighted least-squares fit with a Gaussian kernel K of sigma_o frames, each entry
// weighted by its noise precision 1 / v_u (0 where unobserved), and the decoder variance as a
// zero-mean prior on r:
//
//   x_t = S_d(d)_t + sum_u K(t-u) (y_u - S_d(d)_u) / v_u  /  (sum_u K(t-u) / v_u + 1 / sigma_x^2)
//
// K(0) = 1 (an unnormalised Gaussian). With sigma_o = sigma_d = 0 this is Eq. 11 exactly. The
// decoder then supplies the motion's detail the kernel would blur, and the observation the slow
// part the decoder gets wrong; where no observation lies within the kernel (a long gap) the
// estimate is the decoder's. S_d is a Gaussian smoother of sigma_d frames (0 = off) that removes
// the decoded motion's own jitter. Both widths are in frames of the clip (30 Hz in the
// pipeline) and tuned on a validation split (docs/denoising.md, "Temporal fusion").
#pragma once

#include <torch/torch.h>

namespace mdvae {

struct TemporalFusionOptions {
  double observation_sigma_frames = 0.0;  // sigma_o; 0 = Eq. 11 frame by frame
  double decoder_sigma_frames = 0.0;      // sigma_d; 0 = the decoded motion as it is
  double decoder_variance = 1.0;          // sigma_x^2, in the squared units of the joints
  double truncate = 3.0;                  // kernel half-width in sigmas
  bool PerFrame() const { return observation_sigma_frames == 0.0 && decoder_sigma_frames == 0.0; }
};

// decoded, observed [N,J,3]; mask [N,J] (nonzero = observed); noise_variance [N,J] (one variance
// per joint, the squared units of the joints). Unobserved entries of `observed` and entries whose
// variance is not finite and > 0 carry no weight (they may hold NaN). Returns [N,J,3] float64.
// Throws mdvae::Error for mismatched shapes or negative / non-finite options.
torch::Tensor TemporalFusion(const torch::Tensor& decoded, const torch::Tensor& observed,
                             const torch::Tensor& mask, const torch::Tensor& noise_variance,
                             const TemporalFusionOptions& options);

}  // namespace mdvae
