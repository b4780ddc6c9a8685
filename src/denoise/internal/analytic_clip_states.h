// The per-clip IK work of ClipFromObservation (denoise/observation_clip.h) when the joint
// IK is analytic only (JointIkOptions::iterations = 0, regression mode): the clip's world
// states and the canonical frames of the smoothed observation, as plain loops over the
// clip's frames. The composed torch path (FitJointsIk -> StateFromSequence, and
// GaussianSmoothJoints -> FitRootIk -> CanonicalTransformsOfRoots) is hundreds of ops on
// [30,22,3] tensors for a 1-s clip, milliseconds of dispatch for microseconds of math.
// Same values to float32 rounding (tests/denoise/analytic_clip_states_test.cc keeps the torch
// path as the reference). The float32 roundings of the inputs (joints, betas, rest joints in
// the body's dtype) are kept; the 6D blocks are the IK's rotation matrices' columns and the
// joint slots the IK's own FK positions, where the torch path rounds the rotations through
// float32 axis-angle and re-poses the body in float32 first.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "motion/canonical_frame.h"

namespace mdvae {

class BodyModel;

// joints [N,22,3] float64 metres (filled, finite), weights [N,22] bool (0 = no data term),
// betas [K] float64 (K may be 0: mean shape) -> world states [N,D] float32, what
// StateFromSequence(FitJointsIk(body, joints, weights, betas, fps, {iterations 0}), body)
// gives. Throws like FitJointsIk for bad shapes.
torch::Tensor AnalyticIkStates(const BodyModel& body, const torch::Tensor& joints, const torch::Tensor& weights,
                               const torch::Tensor& betas);

// The canonicalising transform of every frame from the root of the analytic IK of the
// joints smoothed by a Gaussian of sigma_frames (GaussianSmoothJoints on the weights;
// joints never observed keep their values): what ClipFromObservation's FitRootIk +
// CanonicalTransformsOfRoots(rotation, trans + RestPelvis) gives. Same inputs as above.
std::vector<CanonicalTransform> SmoothedRootCanonicalTransforms(const BodyModel& body, const torch::Tensor& joints,
                                                                const torch::Tensor& weights,
                                                                const torch::Tensor& betas, double sigma_frames);

}  // namespace mdvae
