// Regression-mode denoising (seed Sec. 4): one forward pass of the fine-tuned denoiser per
// window (posterior means of x0 and z), windows cross-faded onto the clip (motion/windows.h
// StitchWindows), the final estimate fused with the observation by variance (per frame,
// denoise/variance_fusion.h, or over time, denoise/temporal_fusion.h, as the model's config
// says) and brought back to the input's frame rate. `--mode optimize` is fitting/latent_fit.h.
#pragma once

#include <torch/torch.h>

#include <cmath>
#include <string>
#include <vector>

#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "motion/motion_sequence.h"

namespace mdvae {

class BodyModel;

struct DenoiseOptions {
  int64_t stride = 15;      // window stride (frames at 30 Hz); overlaps are cross-faded
  // Windows per forward pass: 64 keeps each pass's activations in cache (640 cpu-size windows
  // took 1.35 s in passes of 64 against 2.17 s in one pass of 640; bench/denoise_stages_bench).
  int64_t batch_size = 64;
  // RegressionDenoiseBatch only: the clips are split into this many contiguous groups of about
  // equal frame count, denoised side by side on threads of their own (common/worker_threads.h),
  // each group batched as above. With LibTorch's intra-op pool and OpenBLAS at one thread each,
  // the groups are independent pipelines on separate cores: the dispatch-bound small ops of the
  // IK, windows and LSTM steps scale with the cores, which more BLAS threads cannot do.
  int64_t workers = 1;
  // Threads each forward pass is split over (denoise/regression_network.h: every layer's
  // outputs divided between them, a barrier per step): what cuts one clip's latency, where
  // there is nothing to batch. Used only where one pipeline runs (workers = 1 or one clip);
  // keep OpenBLAS at one thread then (the CLI does so for a single input file).
  int network_threads = 1;
  JointIkOptions ik;
};

struct DenoiseResult {
  torch::Tensor joints;          // [N,22,3] fused estimate, metres world
  torch::Tensor decoded_joints;  // [N,22,3] M_beta(decoded states), metres world
  torch::Tensor noise_variance;  // [N,22] E[v] averaged over x,y,z, m^2 (large = unreliable)
  torch::Tensor mask;            // [N,22] bool, the observation's (after PrepareObservation)
  MotionSequence motion;         // decoded SMPL parameters (root_orient, pose_body, trans, betas)
  double fps = 30.0;             // the input's rate
  double runtime_s = NAN;        // wall seconds spent on the clip (set by the caller; key 'runtime_s')
};

// Denoises a prepared 30 Hz clip; results at 30 Hz.
DenoiseResult DenoiseClip(MotionDenoiser& model, const BodyModel& body, const ObservationClip& clip,
                          const DenoiseOptions& options = {});
// The same for many clips at once, their windows sharing forward passes of up to
// options.batch_size windows (what makes regression mode fast on many short clips).
std::vector<DenoiseResult> DenoiseClips(MotionDenoiser& model, const BodyModel& body,
                                        const std::vector<ObservationClip>& clips,
                                        const DenoiseOptions& options = {});

// Joint observations (the .npz schema of denoise/observation.h) at any frame rate; results
// at the input's rate and frame count. Throws "<where>: ..." for unusable input.
DenoiseResult RegressionDenoise(MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                                const std::string& where, const DenoiseOptions& options = {});
// Many observations (where[k] names observations[k] in errors), batched as DenoiseClips.
std::vector<DenoiseResult> RegressionDenoiseBatch(MotionDenoiser& model, const BodyModel& body,
                                                  const std::vector<Observation>& observations,
                                                  const std::vector<std::string>& where,
                                                  const DenoiseOptions& options = {});
// SMPL-parameter observations (AMASS .npz); hands are passed through from the input.
DenoiseResult RegressionDenoiseSequence(MotionDenoiser& model, const BodyModel& body,
                                        const MotionSequence& seq, const std::string& where,
                                        const DenoiseOptions& options = {});

// Throws "<where>: ..." when the model and the body disagree (state size, joint count).
void CheckModelMatchesBody(const MotionDenoiser& model, const BodyModel& body, const std::string& where);

// The output .npz (docs/denoising.md): AMASS keys poses/trans/betas/mocap_framerate plus
// joints, decoded_joints, noise_variance, mask, fps. Atomic.
void WriteDenoiseResult(const std::string& path, const DenoiseResult& result);

}  // namespace mdvae
