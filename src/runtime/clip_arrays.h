// An observed clip ready for the denoiser, and its windows, as plain arrays (the runtime's
// ClipFromObservation and MakeClipWindows, denoise/observation_clip.h): at 30 Hz, missing
// entries filled, world DVAE states from the analytic IK (kernels/clip_states.h), each
// window canonicalised by the frame of the smoothed observation's IK. Same steps, same float32
// roundings as the LibTorch path (the equivalence test holds the outputs to 1e-5).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/canonical_transform.h"
#include "runtime/body_arrays.h"
#include "runtime/observation_arrays.h"

namespace mdvae {

struct ClipArrays {
  std::string name;
  int64_t frames = 0;                                // N at 30 Hz
  std::vector<float> states;                         // [N*D] world states
  std::vector<double> joints;                        // [N*22*3] metres world, filled
  std::vector<char> mask;                            // [N*22] observed
  std::vector<char> input_mask;                      // [frames at the input rate * 22] observed (the result's mask)
  std::vector<double> betas;                         // [K] (K may be 0: mean shape)
  std::vector<CanonicalTransform> frame_transforms;  // [N] or empty (the states' own)
};

// ClipFromObservation's steps with the analytic IK (no refinement iterations). Throws
// "<where>: ..." for an empty, all-missing or single-frame clip.
ClipArrays ClipFromObservationArrays(const ObservationArrays& obs, const BodyArrays& body, const std::string& where,
                                     double canonical_sigma_frames);

// The betas ClipFromObservationArrays denoises `obs` with: its own, else fitted to the bone
// lengths of its prepared frames at 30 Hz (what a long clip's first segment fixes for every
// segment, runtime/runtime_denoise.h). Throws as ClipFromObservationArrays does.
std::vector<double> ClipBetasArrays(const ObservationArrays& obs, const BodyArrays& body, const std::string& where);

struct WindowArrays {
  int64_t count = 0, length = 0, betas = 1;    // W windows of L frames, K betas per window
  std::vector<int64_t> starts;                 // [W]
  std::vector<CanonicalTransform> transforms;  // [W] world -> window canonical
  std::vector<float> states;                   // [W*L*D] canonical
  std::vector<float> y, mask;                  // [W*L*66] canonical joints (cm), mask per coordinate
  std::vector<float> window_betas;             // [W*K] (one zero when the clip has none)
};

// MakeClipWindows(clip, T, stride, cover_end = true): windows of T+1 frames (one of N when N
// < T+1), a last one ending at frame N-1. Throws "<name>: window stride S is longer than the
// model's window of T frames; use a stride of 1..T" and for N < 2.
WindowArrays MakeClipWindowArrays(const ClipArrays& clip, int64_t T, int64_t stride);

}  // namespace mdvae
