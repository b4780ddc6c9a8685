// mdvae finetune: unsupervised fine-tuning of the denoiser (regression mode, seed Sec. 5)
// on noisy clips only. The prior run's decoder and latent prior stay frozen; the encoder,
// the initial-state predictor and the noise predictor are trained on the negative ELBO.
// Writes MODEL_DIR/{best.npz, checkpoint.npz, metrics.csv, denoiser.json}; every finished epoch
// updates checkpoint.npz, which --resume continues (after a --time_budget_minutes stop, a kill
// or a crash) with the same flags. --finetune_init starts the trained parts from an earlier
// denoiser, for a prior trained further (docs/denoising.md has the measurement).
#include <gflags/gflags.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <iostream>

#include "command.h"
#include "common/error.h"
#include "common_flags.h"
#include "npz_inputs.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/finetune.h"
#include "denoise/observation.h"
#include "denoise/observation_clip.h"
#include "prior/checkpoint.h"
#include "smpl/body_model.h"

DEFINE_string(prior, "", "finetune: prior training run folder (best.npz or checkpoint.npz)");
DEFINE_string(finetune_observation, "joints3d",
              "finetune: 'joints3d' (observation schema) or 'smpl' (AMASS .npz parameters)");
DEFINE_int32(finetune_epochs, 500, "finetune: maximum epochs");
DEFINE_int32(finetune_patience, 10, "finetune: stop after this many epochs without a better validation loss");
DEFINE_int32(finetune_batch_size, 0, "finetune: windows per step (0: the prior config's)");
DEFINE_double(finetune_lr, 1e-3, "finetune: Adamax learning rate (HuMoR's 1e-4 needs hundreds of epochs)");
DEFINE_int32(finetune_stride, 10, "finetune: frames between window starts");
DEFINE_double(finetune_max_kl_weight, 1.0,
              "finetune: motion-KL weight the annealing ends at (1: the ELBO; validation always uses 1)");
DEFINE_int32(finetune_anneal_epochs, 5,
             "finetune: motion-KL annealing epochs (0: none; with --finetune_init the default is 0)");
DEFINE_string(finetune_init, "",
              "finetune: start the encoder and both predictors from this fine-tuned denoiser (MODEL_DIR) "
              "instead of the prior's encoder and new predictors, e.g. for a prior trained further");
DEFINE_int32(finetune_val_every, 10, "finetune: every Nth clip (by name) validates");
DEFINE_double(noise_prior_lambda, 4.0, "finetune: noise prior IG(lambda/2, lambda/2 s^2)");
DEFINE_double(noise_prior_scale_cm, 3.0, "finetune: noise prior scale s in cm");
DEFINE_bool(full_elbo, true, "finetune: keep 0.5 E[log v] in the data term (the seed drops it)");

namespace mdvae::app {
namespace {

// --noisy is one folder or a comma-separated list of folders.
std::vector<std::string> NpzFiles(const std::string& dirs) {
  std::vector<std::string> args;
  std::stringstream list(dirs);
  for (std::string dir; std::getline(list, dir, ',');) {
    if (dir.empty()) continue;
    if (!std::filesystem::is_directory(dir)) throw Error("--noisy", dir + " is not a folder");
    args.push_back(dir);
  }
  return CollectNpzInputs(args, "--noisy").files;
}

}  // namespace

MDVAE_COMMAND(finetune, "finetune",
              "--prior RUN_DIR --noisy DIR -o MODEL_DIR [--finetune_epochs 500] [--resume] [--time_budget_minutes M]",
              "Fine-tune the unsupervised denoiser on noisy clips (no clean data)") {
  if (FLAGS_prior.empty()) throw Error("--prior", "a prior training run folder is required");
  if (FLAGS_noisy.empty()) throw Error("--noisy", "a folder of noisy clips is required");
  if (!(FLAGS_finetune_max_kl_weight > 0.0) || FLAGS_finetune_max_kl_weight > 1.0) {
    throw MakeError("--finetune_max_kl_weight", "must be in (0, 1], got ", FLAGS_finetune_max_kl_weight);
  }
  if (!(FLAGS_time_budget_minutes >= 0)) {
    throw MakeError("--time_budget_minutes", "must be >= 0, got ", FLAGS_time_budget_minutes);
  }
  const std::string out_dir = RequireOutputFlag("finetune");
  const std::string checkpoint = FindModelCheckpoint(FLAGS_prior);
  MotionDvae dvae = LoadModelFromCheckpoint(checkpoint);
  const BodyModel body = BodyModel::Load(BodyPathFromFlags());
  if (dvae->config().state_dim != 201) {
    throw MakeError(checkpoint, "prior state_dim ", dvae->config().state_dim, " is not the body state's 201");
  }

  DenoiserConfig config;
  config.observation = FLAGS_finetune_observation;
  config.noise_prior_lambda = FLAGS_noise_prior_lambda;
  config.noise_prior_scale_cm = FLAGS_noise_prior_scale_cm;
  config.full_elbo = FLAGS_full_elbo;
  if (FLAGS_decoder_variance_cm2 != 0.0) config.decoder_variance_cm2 = FLAGS_decoder_variance_cm2;
  config.canonical_sigma_frames = FLAGS_canonical_sigma_frames == -1.0 ? kFinetuneCanonicalSigmaFrames
                                                                        : FLAGS_canonical_sigma_frames;
  config.fusion_observation_sigma_frames = FLAGS_fusion_observation_sigma_frames == -1.0
                                               ? kFinetuneFusionObservationSigmaFrames
                                               : FLAGS_fusion_observation_sigma_frames;
  config.fusion_decoder_sigma_frames = FLAGS_fusion_decoder_sigma_frames == -1.0 ? kFinetuneFusionDecoderSigmaFrames
                                                                                 : FLAGS_fusion_decoder_sigma_frames;
  if (FLAGS_fusion_decoder_sharp_speed_m_s != -1.0) config.fusion_decoder_sharp_speed_m_s = FLAGS_fusion_decoder_sharp_speed_m_s;
  if (FLAGS_fusion_decoder_sharp_sigma_frames != -1.0) {
    config.fusion_decoder_sharp_sigma_frames = FLAGS_fusion_decoder_sharp_sigma_frames;
  }
  config.window = dvae->config().window;
  config.stride = FLAGS_finetune_stride;
  config.prior_config = DvaeConfigToJson(dvae->config());
  config.Validate("finetune flags");
  if (FLAGS_seed >= 0) torch::manual_seed(FLAGS_seed);
  MotionDenoiser model(dvae, config);
  // A warm start is already past the annealing: starting the KL weight at 0 again would first
  // pull the encoder away from the prior it has learnt to match.
  int anneal_epochs = FLAGS_finetune_anneal_epochs;
  if (!FLAGS_finetune_init.empty()) {
    const std::string init = FindDenoiserCheckpoint(FLAGS_finetune_init);
    LoadFineTunedWeights(ReadNpz(init), model);
    if (gflags::GetCommandLineFlagInfoOrDie("finetune_anneal_epochs").is_default) anneal_epochs = 0;
    std::cerr << "finetune: encoder and predictors from " << init << ", KL annealing over " << anneal_epochs
              << " epochs\n";
  }

  std::vector<ObservationClip> clips;
  std::vector<std::string> too_short;
  for (const std::string& file : NpzFiles(FLAGS_noisy)) {
    ObservationClip clip = config.observation == "smpl" ? ClipFromSequence(ReadAmass(file), body, file)
                                                        : ClipFromObservation(ReadObservation(file), body, file, {},
                                                                              config.canonical_sigma_frames);
    // A corpus may hold takes shorter than one window: they cannot train, so they are
    // listed and left out rather than failing the whole run.
    if (clip.num_frames() < config.window + 1) {
      too_short.push_back(file);
      continue;
    }
    clips.push_back(std::move(clip));
  }
  if (!too_short.empty()) {
    std::cerr << "finetune: skipping " << too_short.size() << " clip(s) shorter than " << config.window + 1
              << " frames at 30 Hz, e.g. " << too_short[0] << "\n";
  }
  if (clips.empty()) throw MakeError("--noisy", "no clip has the ", config.window + 1, " frames a window needs");
  FinetuneOptions options;
  options.max_epochs = FLAGS_finetune_epochs;
  options.patience = FLAGS_finetune_patience;
  options.batch_size = FLAGS_finetune_batch_size > 0 ? FLAGS_finetune_batch_size : dvae->config().batch_size;
  options.learning_rate = FLAGS_finetune_lr;
  options.anneal_epochs = anneal_epochs;
  options.max_kl_weight = FLAGS_finetune_max_kl_weight;
  options.stride = FLAGS_finetune_stride;
  options.val_every = FLAGS_finetune_val_every;
  options.seed = static_cast<uint64_t>(std::max(0, FLAGS_seed));
  options.progress = FLAGS_progress;
  options.out_dir = out_dir;
  options.resume = FLAGS_resume;
  options.time_budget_minutes = FLAGS_time_budget_minutes;
  const FinetuneResult r = FinetuneDenoiser(model, body, std::move(clips), options);
  std::cout << "finetune: "
            << (r.epochs.empty() ? "no epoch to run"
                                 : "epochs " + std::to_string(r.first_epoch + 1) + "-" +
                                       std::to_string(r.first_epoch + r.epochs.size()))
            << " (" << r.stop_reason << "), " << r.train_windows << " train / " << r.val_windows
            << " val windows, best val loss " << r.best_val_loss << " (epoch " << r.best_epoch + 1 << ") -> "
            << out_dir << "\n";
  return 0;
}

}  // namespace mdvae::app
