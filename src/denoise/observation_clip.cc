#include "denoise/observation_clip.h"

#include <cmath>
#include <vector>

#include "common/error.h"
#include "denoise/internal/analytic_clip_states.h"
#include "config/denoiser_config.h"
#include "denoise/internal/shape_from_joints.h"
#include "geometry/rotations.h"
#include "motion/gap_fill.h"
#include "motion/gaussian_kernel.h"
#include "motion/motion_state.h"
#include "motion/resample.h"
#include "motion/windows.h"
#include "smpl/body_model.h"

namespace mdvae {

namespace {

// Observed only if every frame blended in (with weight > 0) is observed.
torch::Tensor ResampleMask(const torch::Tensor& mask, double src_fps, double dst_fps) {
  if (std::abs(src_fps - dst_fps) < 1e-9) return mask.to(torch::kBool);  // ResampleLinear's identity
  return ResampleLinear(mask.to(torch::kFloat64), src_fps, dst_fps).ge(1.0 - 1e-9);
}

// [N,22] bool: true in every frame for a joint observed in any frame.
torch::Tensor ObservedSomewhere(const torch::Tensor& mask) {
  const torch::Tensor m = mask.to(torch::kBool).contiguous();
  const int64_t n = m.size(0), joints = m.size(1);
  const bool* p = m.data_ptr<bool>();
  std::vector<char> any(static_cast<size_t>(joints), 0);
  for (int64_t i = 0; i < n * joints; ++i) any[i % joints] |= p[i];
  torch::Tensor out = torch::empty({n, joints}, torch::kBool);
  bool* o = out.data_ptr<bool>();
  for (int64_t i = 0; i < n * joints; ++i) o[i] = any[i % joints];
  return out;
}

}  // namespace

torch::Tensor ClipBetas(const Observation& prepared, const BodyModel& body) {
  if (prepared.betas.defined()) return prepared.betas;
  // Joints alone: fit the shape once from the bone lengths (denoise/internal/shape_from_joints.h).
  return FitBetasToBoneLengths(body, ResampleLinear(prepared.joints, prepared.fps, kDefaultTargetFps),
                               ResampleMask(prepared.mask, prepared.fps, kDefaultTargetFps));
}

ObservationClip ClipFromObservation(const Observation& obs, const BodyModel& body,
                                    const std::string& where, const JointIkOptions& ik,
                                    double canonical_sigma_frames) {
  const Observation prepared = PrepareObservation(obs, where);
  ObservationClip clip;
  clip.name = where;
  clip.joints = ResampleLinear(prepared.joints, prepared.fps, kDefaultTargetFps);
  clip.mask = ResampleMask(prepared.mask, prepared.fps, kDefaultTargetFps);
  if (clip.joints.size(0) < 2) {
    throw MakeError(where, "clip too short: ", clip.joints.size(0), " frame(s) at 30 Hz, need >= 2");
  }
  clip.betas = ClipBetas(prepared, body);
  // The IK reads the filled joints (PrepareObservation) of every joint observed somewhere in
  // the clip: with the mask alone, a frame with nothing observed gets its root at the origin,
  // and a window starting there a canonical frame and an x0 metres off.
  const auto ik_weights = ObservedSomewhere(clip.mask);
  if (ik.iterations <= 0) {
    // The analytic IK alone (regression mode): plain loops, the same values to rounding
    // (denoise/internal/analytic_clip_states.h).
    clip.states = AnalyticIkStates(body, clip.joints, ik_weights, clip.betas);
    if (canonical_sigma_frames > 0) {
      clip.frame_transforms =
          SmoothedRootCanonicalTransforms(body, clip.joints, ik_weights, clip.betas, canonical_sigma_frames);
    }
    return clip;
  }
  const MotionSequence seq = FitJointsIk(body, clip.joints, ik_weights, clip.betas, kDefaultTargetFps, ik);
  clip.states = StateFromSequence(seq, body, torch::kFloat32);
  if (canonical_sigma_frames > 0) {
    // The smoothing baseline's arithmetic (eval/gaussian_smoother.h): fill, then the kernel.
    auto smoothed = GaussianSmoothFrames(InterpolateMissingJoints(clip.joints, ik_weights), canonical_sigma_frames,
                                         kDefaultGaussianTruncate);
    smoothed = torch::where(torch::isfinite(smoothed), smoothed, clip.joints);  // never-observed joints
    // Only the root of each frame matters here, so no states (FK); the pelvis is trans +
    // J_0(beta) (SMPL rotates about it).
    const MotionSequence frames = FitJointsIk(body, smoothed, ik_weights, clip.betas, kDefaultTargetFps, ik);
    clip.frame_transforms = CanonicalTransformsOfRoots(
        AxisAngleToMatrix(frames.root_orient),
        frames.trans + RestPelvis(body, clip.betas.to(torch::kFloat64).reshape({-1})));
  }
  return clip;
}

ObservationClip ClipFromSequence(const MotionSequence& input, const BodyModel& body,
                                 const std::string& where) {
  ValidateSequence(input, where);
  const MotionSequence seq = std::abs(input.fps - kDefaultTargetFps) > 1e-9
                                 ? ResampleSequence(input, kDefaultTargetFps)
                                 : input;
  if (seq.num_frames() < 2) {
    throw MakeError(where, "clip too short: ", seq.num_frames(), " frame(s) at 30 Hz, need >= 2");
  }
  ObservationClip clip;
  clip.name = where;
  clip.states = StateFromSequence(seq, body, torch::kFloat32);
  clip.joints = UnpackState(clip.states.to(torch::kFloat64)).joints;
  clip.mask = torch::ones({seq.num_frames(), 22}, torch::kBool);
  clip.betas = seq.betas.defined() ? seq.betas : torch::zeros({0}, torch::kFloat64);
  return clip;
}

ClipWindows MakeClipWindows(const ObservationClip& clip, int64_t T, int64_t stride, bool cover_end) {
  const int64_t n = clip.num_frames();
  if (n < 2) throw MakeError(clip.name, "clip too short: ", n, " frame(s), need >= 2");
  if (cover_end && stride > T) {
    // Windows hold T+1 frames: a longer stride leaves frames with no estimate (or, at T+1,
    // windows that share no frame to cross-fade over).
    throw MakeError(clip.name, "window stride ", stride, " is longer than the model's window of ", T,
                    " frames; use a stride of 1..", T);
  }
  WindowOptions options;
  options.frames = std::min<int64_t>(T, n - 1);
  options.stride = stride;
  options.cover_end = cover_end;
  const StateWindows w = MakeStateWindows(clip.states, options, clip.frame_transforms);
  ClipWindows out;
  out.length = options.frames + 1;
  out.starts = w.starts;
  out.transforms = w.transforms;
  const int64_t count = static_cast<int64_t>(w.starts.size());
  const auto index = (torch::tensor(w.starts, torch::kInt64).unsqueeze(1) + torch::arange(out.length, torch::kInt64))
                         .reshape({-1});
  const auto world = clip.joints.index_select(0, index).view({count, out.length, 22, 3});
  out.batch.states = w.x.to(torch::kFloat32);
  out.batch.y = (TransformPointSets(w.transforms, world) * kStateUnitsPerMetre).reshape({count, out.length, 66})
                    .to(torch::kFloat32);
  out.batch.mask = clip.mask.index_select(0, index).view({count, out.length, 22, 1}).expand({count, out.length, 22, 3})
                       .reshape({count, out.length, 66}).to(torch::kFloat32);
  out.batch.betas = clip.betas.numel() > 0
                        ? clip.betas.to(torch::kFloat32).view({1, -1}).expand({count, -1}).contiguous()
                        : torch::zeros({count, 1}, torch::kFloat32);
  return out;
}

}  // namespace mdvae
