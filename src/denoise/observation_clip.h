// An observed clip ready for the denoiser: at the network's 30 Hz, missing entries filled,
// with world DVAE states (per-frame IK of the joints, or the observed SMPL parameters), and
// its windows canonicalised from the NOISY states by the training rule (frame 0 of each
// window, motion/canonical_frame.h).
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

#include "denoise/joint_ik.h"
#include "denoise/denoiser_batch.h"
#include "denoise/observation.h"
#include "motion/canonical_frame.h"
#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

struct ObservationClip {
  std::string name;      // file it came from (error messages, output names)
  torch::Tensor states;  // [N,D] float32 world states at 30 Hz
  torch::Tensor joints;  // [N,22,3] float64 metres world, filled
  torch::Tensor mask;    // [N,22] bool
  torch::Tensor betas;   // [K] float64 (K may be 0: mean shape)
  // One per frame, or empty (= the states' own): the transforms that canonicalise a window
  // starting there, from the root of the IK of the smoothed joints (ClipFromObservation's
  // canonical_sigma_frames).
  std::vector<CanonicalTransform> frame_transforms;
  int64_t num_frames() const { return states.size(0); }
};

// Prepares (PrepareObservation), resamples to 30 Hz (a resampled entry is observed only if
// every input frame it blends is), runs the joint IK and packs states. Betas: the
// observation's `betas` when present (the mean observed shape), else fitted to the bone
// lengths (denoise/internal/shape_from_joints.h).
// canonical_sigma_frames > 0: each window's canonical frame comes from the IK of the joints
// smoothed by a Gaussian of that many frames (InferenceOptions::canonical_sigma_frames; one
// noisy frame's heading is far off, while the prior only saw heading 0 at x_0); 0: the raw
// observation's. Throws "<where>: ..." for an empty, all-missing or single-frame clip.
ObservationClip ClipFromObservation(const Observation& obs, const BodyModel& body,
                                    const std::string& where, const JointIkOptions& ik = {},
                                    double canonical_sigma_frames = 0.0);
// The body shape ClipFromObservation gives a prepared observation (PrepareObservation): its
// own betas, else those fitted to the bone lengths of its frames at 30 Hz.
torch::Tensor ClipBetas(const Observation& prepared, const BodyModel& body);
// SMPL-parameter observations: states via StateFromSequence, joints = their FK, mask all 1.
ObservationClip ClipFromSequence(const MotionSequence& seq, const BodyModel& body,
                                 const std::string& where);

struct ClipWindows {
  DenoiserBatch batch;                         // [W,L,...] canonical, float32
  std::vector<int64_t> starts;                 // [W]
  std::vector<CanonicalTransform> transforms;  // [W] world -> window canonical
  int64_t length = 0;                          // L = min(T+1, N)
};

// Windows of T+1 frames (one window of N frames when N < T+1). cover_end adds a last window
// ending at frame N-1 (inference). Throws for N < 2.
ClipWindows MakeClipWindows(const ObservationClip& clip, int64_t T, int64_t stride, bool cover_end);

}  // namespace mdvae
