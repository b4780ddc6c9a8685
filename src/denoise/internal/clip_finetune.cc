#include "denoise/internal/clip_finetune.h"

#include <chrono>

#include "denoise/internal/elbo_terms.h"
#include "denoise/finetune.h"
#include "denoise/internal/regression_denoise.h"
#include "prior/adamax.h"
#include "smpl/body_model.h"

namespace mdvae {

MotionDenoiser CloneDenoiser(const MotionDenoiser& model) {
  MotionDenoiser copy(MotionDvae(model->dvae()->config()), model->config());
  torch::NoGradGuard no_grad;
  auto copy_all = [](const torch::OrderedDict<std::string, torch::Tensor>& from,
                     torch::OrderedDict<std::string, torch::Tensor> to) {
    for (const auto& item : from) {
      torch::Tensor& dst = to[item.key()];
      dst.set_data(item.value().detach().clone());
    }
  };
  copy_all(model->named_parameters(), copy->named_parameters());
  copy_all(model->named_buffers(), copy->named_buffers());
  copy->train(model->is_training());
  return copy;
}

ClipFinetuneSummary FinetuneOnClip(MotionDenoiser& model, const BodyModel& body, const DenoiserBatch& batch,
                                   const ClipFinetuneOptions& options) {
  options.Validate("finetune-clip options");
  const auto t0 = std::chrono::steady_clock::now();
  ClipFinetuneSummary s;
  s.windows = batch.y.size(0);
  const int chunk = static_cast<int>(std::max<int64_t>(1, s.windows));
  s.initial_loss = EvaluateDenoiserLoss(model, body, batch, chunk);
  Adamax optimizer(model->TrainableParameters(), AdamaxOptions(options.learning_rate));
  auto rng = at::make_generator<at::CPUGeneratorImpl>(options.seed);
  model->train(true);
  for (int i = 0; i < options.iterations; ++i) {
    optimizer.zero_grad();
    const DenoiserOutput out = model->Forward(batch, /*sample=*/true, rng);
    DenoiserLoss(out, batch, body, model->config(), 1.0).total.backward();
    optimizer.step();
  }
  model->eval();
  s.iterations = options.iterations;
  s.final_loss = EvaluateDenoiserLoss(model, body, batch, chunk);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

DenoiseResult FinetuneClipDenoiseClip(const MotionDenoiser& model, const BodyModel& body,
                                      const ObservationClip& clip, const DenoiseOptions& options,
                                      const InferenceOptions& inference, ClipFinetuneSummary* summary) {
  MotionDenoiser tuned = CloneDenoiser(model);
  const ClipWindows w = MakeClipWindows(clip, tuned->config().window, options.stride, true);
  const ClipFinetuneSummary s = FinetuneOnClip(tuned, body, w.batch, options.finetune_clip);
  if (summary) *summary = s;
  return std::move(RegressionDenoiseClips(tuned, body, {clip}, options, inference)[0]);
}

}  // namespace mdvae
