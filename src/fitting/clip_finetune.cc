#include "fitting/clip_finetune.h"

#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "denoise/elbo_terms.h"
#include "denoise/finetune.h"
#include "denoise/denoise_result_assembly.h"
#include "prior/adamax.h"
#include "smpl/body_model.h"

namespace mdvae {

void ClipFinetuneOptions::Validate(const std::string& where) const {
  if (iterations < 0) throw MakeError(where, "iterations must be >= 0, got ", iterations);
  if (!(learning_rate > 0)) throw MakeError(where, "learning rate must be > 0, got ", learning_rate);
  if (stride < 1) throw MakeError(where, "window stride must be >= 1, got ", stride);
}

std::string ClipFinetuneSummary::OneLine() const {
  std::ostringstream s;
  s << "finetune-clip: " << windows << " window(s), " << iterations << " iterations, loss " << initial_loss
    << " -> " << final_loss << ", " << seconds << " s";
  return s.str();
}

std::string ClipFinetuneSummary::ToJson() const {
  nlohmann::ordered_json j;
  j["mode"] = "finetune-clip";
  j["windows"] = windows;
  j["iterations"] = iterations;
  j["initial_loss"] = initial_loss;
  j["final_loss"] = final_loss;
  j["seconds"] = seconds;
  return j.dump(2) + "\n";
}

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
    const DenoiserOutput out = model->Forward(batch, true, rng);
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
                                      const ObservationClip& clip, const ClipFinetuneOptions& options,
                                      ClipFinetuneSummary* summary) {
  CheckModelMatchesBody(model, body, clip.name);
  MotionDenoiser tuned = CloneDenoiser(model);
  const ClipWindows w = MakeClipWindows(clip, tuned->config().window, options.stride, true);
  const ClipFinetuneSummary s = FinetuneOnClip(tuned, body, w.batch, options);
  if (summary) *summary = s;
  DenoiseOptions regression;
  regression.stride = options.stride;
  regression.ik = options.ik;
  return DenoiseClip(tuned, body, clip, regression);
}

DenoiseResult FinetuneClipDenoise(const MotionDenoiser& model, const BodyModel& body, const Observation& obs,
                                  const std::string& where, const ClipFinetuneOptions& options,
                                  ClipFinetuneSummary* summary) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromObservation(obs, body, where, ResolveIkOptions(options.ik, model->config()));
  return FinishObservationResult(FinetuneClipDenoiseClip(model, body, clip, options, summary), obs, where);
}

DenoiseResult FinetuneClipDenoiseSequence(const MotionDenoiser& model, const BodyModel& body,
                                          const MotionSequence& seq, const std::string& where,
                                          const ClipFinetuneOptions& options, ClipFinetuneSummary* summary) {
  CheckModelMatchesBody(model, body, where);
  const ObservationClip clip = ClipFromSequence(seq, body, where);
  return FinishSequenceResult(FinetuneClipDenoiseClip(model, body, clip, options, summary), seq);
}

}  // namespace mdvae
