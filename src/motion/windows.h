// Cutting a sequence (or its states [N,D]) into training/inference windows of T+1
// frames, x_0 plus T = 30 frames, each canonicalised from its own first frame; and
// stitching per-window outputs back onto the sequence timeline.
//
// T = 30 frames is 1 s at 30 Hz, the seed's training length ("direct dependencies
// between poses rarely exceed 1 second"). The training stride of 10 frames (1/3 s)
// gives each frame three windows per epoch, at different offsets from x_0, without
// making epochs much longer than one pass over the data.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "motion/canonical_frame.h"
#include "motion/motion_sequence.h"

namespace mdvae {

constexpr int64_t kWindowFrames = 30;   // T (the window holds T + 1 frames with x_0)
constexpr int64_t kTrainingStride = 10;

struct WindowOptions {
  int64_t frames = kWindowFrames;  // T
  int64_t stride = kTrainingStride;
  // Add one last window ending at frame N-1 when the stride does not land there, so that
  // every frame is covered (inference on long clips). Training leaves it off.
  bool cover_end = false;
};

// First frames of the windows of `num_frames` frames: 0, stride, ... while the window's
// T+1 frames fit (none when num_frames < T+1), plus N-1-T with cover_end.
// Throws mdvae::Error("windows: ...") for T < 1 or stride < 1.
std::vector<int64_t> WindowStarts(int64_t num_frames, const WindowOptions& options);

struct StateWindows {
  torch::Tensor x;                             // [W, T+1, D], each canonical
  std::vector<int64_t> starts;                 // [W] first frame in the sequence
  std::vector<CanonicalTransform> transforms;  // [W] world -> that window's canonical frame
};
// Windows of world states x [N,D] (motion/motion_state.h), each canonicalised by the
// transform of its first frame: frame_transforms[start] when given (one per frame of x),
// else x's own (CanonicalTransformsOfStates). Denoising passes the frames of the smoothed
// observation there: the heading of one noisy frame is off by ~30 degrees under 4 cm joint
// noise (the hips are 13 cm apart), and the prior only ever saw heading 0 at x_0.
StateWindows MakeStateWindows(const torch::Tensor& x, const WindowOptions& options = {},
                              const std::vector<CanonicalTransform>& frame_transforms = {});

struct SequenceWindow {
  int64_t start = 0;
  MotionSequence seq;            // T+1 frames, canonical
  CanonicalTransform transform;  // world -> canonical
};
// Windows of a sequence; rest_pelvis = J_0(beta) (see canonical_frame.h, RestPelvis).
std::vector<SequenceWindow> MakeSequenceWindows(const MotionSequence& seq,
                                                const torch::Tensor& rest_pelvis,
                                                const WindowOptions& options = {});

// Linear cross-fade weights [W, L] of windows of L frames at `starts` (sorted): a window's
// weight rises from 1/(o+1) to 1 over its overlap o with the previous window and falls
// symmetrically over its overlap with the next, so two overlapping windows' weights sum
// to 1 frame by frame (with more overlap the weights are normalised in StitchWindows).
torch::Tensor CrossFadeWeights(const std::vector<int64_t>& starts, int64_t window_length);

// Blends per-window values [W, L, ...] (already in one common frame) onto frames
// 0..num_frames-1 with CrossFadeWeights: [num_frames, ...]. Throws mdvae::Error("stitch: ...")
// if a frame is covered by no window or a window runs past num_frames.
torch::Tensor StitchWindows(const torch::Tensor& values, const std::vector<int64_t>& starts,
                            int64_t num_frames);

// Maps canonical per-window states [W, L, D] back to the world with each window's inverse
// transform, then stitches them: [num_frames, D] (blended 6D blocks are not exactly
// orthonormal; UnpackState projects them back by Gram-Schmidt).
torch::Tensor StitchStateWindows(const torch::Tensor& x, const std::vector<int64_t>& starts,
                                 const std::vector<CanonicalTransform>& transforms,
                                 int64_t num_frames);

}  // namespace mdvae
