// Eq. 11 extended over time: the final estimate of a whole clip from its decoded motion, the
// observation and the predicted noise variance.
//
// Eq. 11 fuses frame by frame, so the fused joints keep sigma_x^2 / (v + sigma_x^2) of the
// observation's jitter (about a third at the shipped settings), and the decoded motion alone
// is off by a slowly varying error (root drift, pose bias over a window) plus some jitter of its
// own. Here the correction r_t = x_t - S_d(d)_t of the (optionally smoothed) decoded motion is
// estimated from the residuals e_u = y_u - S_d(d)_u of neighbouring frames instead of frame t
// alone: a local weighted least-squares fit with a Gaussian kernel K of sigma_o frames, each
// entry weighted by its noise precision w_u = 1 / v_u, and a zero-mean prior of variance s_t^2
// on r:
//
//   x_t = S_d(d)_t + sum_u K(t-u) w_u e_u  /  (sum_u K(t-u) w_u + 1 / s_t^2)
//
// K(0) = 1 (an unnormalised Gaussian). Two refinements, each an option:
//  - adapt_decoder_variance: s_t^2 = max(sigma_x^2, local mean of |e|^2 / 3 minus the local mean
//    noise variance), over a kernel of 2 sigma_o frames on the observed entries: the decoder's
//    own error where it exceeds sigma_x^2 (a fixed sigma_x^2 pulls the estimate towards a decoder
//    that is 0.2-0.7 m off on fast runs the prior cannot follow);
//  - bridge_gaps: across unobserved frames the residual is interpolated linearly between the
//    nearest observed ones (held at the clip's ends) with the joint's mean precision, so that a
//    gap follows the decoder's shape anchored at both ends instead of the bare decoder.
//  - local_linear: the correction near t is fitted as a + b (u - t) rather than a constant a
//    (the prior still on a alone), and x_t takes a. Where the kernel's weights are symmetric
//    about t the slope drops out and a is the constant fit; where they are not, at the newest
//    frames of a stream, the constant fit of a one-sided window lags a moving residual by about
//    sigma_o frames' worth of its trend, and the line does not.
//  - decoder_sharp_speed s_h: where a joint moves fast, the smoothed decoded motion gives way to
//    the raw one, S_d(d) + a (d - S_d(d)) with a = s^2 / (s^2 + s_h^2) and s the smoothed joint's
//    speed (units per frame). The smoothing is there for the decoder's jitter on slow joints; on
//    a fast limb it takes the true acceleration too (sigma_d = 2 frames keeps ~45% of a 3 Hz
//    swing's), and the decoded motion alone has about the ground truth's there.
//  - decoder_sharp_sigma_frames sigma_s: what a fast joint gives way to is S_s(d), a lighter
//    smoothing of sigma_s frames, rather than the raw d (0): the fast limb keeps most of its
//    acceleration without the decoder's frame-to-frame jitter (the raw form's acceleration error
//    on fast motion, docs/results/2026-12-25_fusion_sharp_sigma.md).
// With sigma_o = sigma_d = 0 and no refinement this is Eq. 11 exactly. S_d is a Gaussian
// smoother of sigma_d frames (0 = off) that removes the decoded motion's own jitter. Both widths
// are in frames of the clip (30 Hz in the pipeline) and tuned on a validation split
// (docs/denoising.md, "Temporal fusion").
#pragma once

#include <cstdint>

namespace mdvae {

struct TemporalFusionOptions {
  double observation_sigma_frames = 0.0;  // sigma_o; 0 = Eq. 11 frame by frame
  double decoder_sigma_frames = 0.0;      // sigma_d; 0 = the decoded motion as it is
  double decoder_variance = 1.0;          // sigma_x^2, in the squared units of the joints
  double truncate = 3.0;                  // kernel half-width in sigmas
  double decoder_sharp_speed = 0.0;       // s_h (units per frame); 0 = S_d everywhere
  double decoder_sharp_sigma_frames = 0.0;  // sigma_s, what fast joints get; 0 = the raw decoded motion
  bool adapt_decoder_variance = true;     // s_t^2 from the local residual power (>= decoder_variance)
  bool bridge_gaps = true;                // interpolate the residual across unobserved frames
  bool local_linear = false;              // fit a line, not a constant, to the residuals near t
  bool PerFrame() const { return observation_sigma_frames == 0.0 && decoder_sigma_frames == 0.0; }
};

// Throws mdvae::Error("TemporalFusion: ...") for negative or non-finite options.
void CheckTemporalFusionOptions(const TemporalFusionOptions& options);

// The fusion on contiguous float64 buffers (LibTorch-free): decoded, observed [n*joints*3],
// mask [n*joints] (nonzero = observed), noise_variance [n*joints] -> out [n*joints*3].
// Unobserved entries of `observed` and entries whose variance is not finite and > 0 are never
// read (they may hold NaN). Checks the options.
void TemporalFusionFrames(const double* decoded, const double* observed, const double* mask,
                          const double* noise_variance, int64_t n, int64_t joints,
                          const TemporalFusionOptions& options, double* out);

}  // namespace mdvae
