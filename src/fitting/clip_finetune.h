// `mdvae denoise --mode finetune-clip`, the seed's own optimisation mode (Sec. 5.2: a fixed
// number of iterations per clip, 50 on AMASS, 200 on i3DB): a COPY of the denoiser has its
// encoder, initial-state and noise predictors fine-tuned on the windows of the clip itself
// (Adamax on the negative ELBO of denoise/elbo_terms.h, decoder and prior frozen, full KL
// weight), then regression mode runs with the tuned copy. The loaded model is untouched, so
// every clip starts from the same weights.
#pragma once

#include <cstdint>
#include <string>

#include "denoise/joint_ik.h"
#include "denoise/motion_denoiser.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "denoise/regression_denoise.h"

namespace mdvae {

class BodyModel;

struct ClipFinetuneOptions {
  int iterations = 50;
  double learning_rate = 1e-3;  // Adamax; one clip gives few steps, so 10x the dataset fine-tuning's
  uint64_t seed = 0;            // reparameterisation noise
  int64_t stride = 15;          // windows (those of regression mode)
  JointIkOptions ik;

  void Validate(const std::string& where) const;
};

struct ClipFinetuneSummary {
  int iterations = 0;
  int64_t windows = 0;
  double initial_loss = 0, final_loss = 0;  // negative ELBO per window, posterior-mean pass
  double seconds = 0;

  std::string OneLine() const;
  std::string ToJson() const;
};

// A new denoiser with the same configs and a copy of every parameter and buffer.
MotionDenoiser CloneDenoiser(const MotionDenoiser& model);

// Fine-tunes `model` in place on `batch` (the windows of one clip).
ClipFinetuneSummary FinetuneOnClip(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                                   const ClipFinetuneOptions& options);

// Clone, FinetuneOnClip on the clip's windows, DenoiseClip with the copy (30 Hz result).
DenoiseResult FinetuneClipDenoiseClip(const MotionDenoiser& model, const BodyModel& body,
                                      const ObservationClip& clip, const ClipFinetuneOptions& options,
                                      ClipFinetuneSummary* summary = nullptr);
// At the input's rate, as RegressionDenoise / RegressionDenoiseSequence.
DenoiseResult FinetuneClipDenoise(const MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                                  const std::string& where, const ClipFinetuneOptions& options,
                                  ClipFinetuneSummary* summary = nullptr);
DenoiseResult FinetuneClipDenoiseSequence(const MotionDenoiser& model, const BodyModel& body,
                                          const MotionSequence& seq, const std::string& where,
                                          const ClipFinetuneOptions& options,
                                          ClipFinetuneSummary* summary = nullptr);

}  // namespace mdvae
