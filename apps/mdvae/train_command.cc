// mdvae train: trains the Motion-DVAE prior on a dataset folder written by
// `mdvae build-dataset` (prior/trainer.h). Data-parallel when WORLD_SIZE > 1
// (MASTER_ADDR, MASTER_PORT, RANK, WORLD_SIZE; one process per rank).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "common/csv_line.h"
#include "common/error.h"
#include "common_flags.h"
#include "prior/distributed.h"
#include "config/dvae_config.h"
#include "prior/motion_dataset.h"
#include "prior/body_regulariser.h"
#include "prior/trainer.h"
#include "prior/window_sampling.h"
#include "fitting/take_split.h"
#include "smpl/body_model_data.h"

DEFINE_string(data, "", "train: dataset folder (manifest.csv + one .npz per take)");
DEFINE_string(out, "", "train: run folder (checkpoint.npz, best.npz, metrics.csv, config.json)");
DEFINE_int32(epochs, 0, "train: epochs (0: the config's)");
DEFINE_int32(train_schedule_epochs, 0,
             "train: epochs the learning-rate milestones and KL annealing are scaled to (0: --epochs); "
             "epochs past it run at the final learning rate (extends a finished run without rescaling)");
DEFINE_int32(batch_size, 0, "train: windows per step over all ranks (0: the config's)");
DEFINE_double(lr, 0.0, "train: base learning rate (0: the config's)");
DEFINE_int32(stride, 10, "train: frames between the starts of training windows");
DEFINE_int64(max_windows, 0, "train: use at most this many training windows (0: all)");
DEFINE_int64(train_max_steps, 0, "train: stop after this many steps in this invocation (0: no limit)");
DEFINE_double(train_reg_weight, 1.0, "train: weight of the SMPL regulariser (0: off)");
DEFINE_int32(train_vertex_stride, 0,
             "train: also regularise every Nth mesh vertex, as the seed does with all of them "
             "(0: joints only, the default: vertices make a step ~20x slower)");

DEFINE_double(train_beta2, 0.999, "train: Adamax's beta2 (decay of its infinity norm)");
DEFINE_double(train_grad_clip, 0.0, "train: clip the global gradient norm to this (0: off)");
DEFINE_int32(train_kl_anneal, 50,
             "train: KL weight annealed 0 -> 1 over this many epochs of a 200-epoch run, scaled "
             "to --epochs (0: no annealing)");

DEFINE_double(train_kl_max, 1.0,
              "train: final KL weight (beta; the seed's 1); beta < 1 equals a decoder variance of beta");

DEFINE_bool(train_sample, true,
            "train: draw z from the posterior (false: use its means, a diagnostic without sampling noise)");

DEFINE_double(train_mirror, 0.0,
              "train: mirror each training window left-right with this probability (0: off; "
              "docs/prior.md measures 0.5)");

DEFINE_double(train_dropout, 0.0,
              "train: dropout probability on the hidden activations of every MLP during training "
              "steps, in [0, 1) (0: off; docs/prior.md measures it)");

DEFINE_double(train_source_balance, 0.0,
              "train: draw each training window with a probability proportional to n^-B, n the "
              "windows of its source folder (the folder of the file it was imported from, the "
              "manifest's source column), with replacement: 1 gives every folder the same share "
              "of an epoch, 0 (the seed's recipe) visits every window once");
DEFINE_string(train_speeds, "1",
              "train: playback speeds of the training takes, comma-separated, each in [0.5, 2] "
              "(time warping: \"0.8,1,1.25\" adds every take played a fifth slower and a quarter "
              "faster; validation stays as captured)");

DEFINE_bool(train_resume_new_data, false,
            "train: with --resume, continue the run on training data of another size (e.g. "
            "--train_speeds switched on); its unfinished epoch starts again");

namespace mdvae::app {
namespace {

std::vector<double> ParseSpeeds(const std::string& list) {
  std::vector<double> out;
  for (const std::string& item : SplitFlagList(list)) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size()) throw MakeError("--train_speeds", "'", item, "' is not a number");
    if (!(v >= 0.5 && v <= 2.0)) throw MakeError("--train_speeds", "each must be in [0.5, 2], got ", v);
    out.push_back(v);
  }
  if (out.empty()) throw Error("--train_speeds", "no playback speed given");
  return out;
}

bool SplitHasTakes(const std::string& dataset_dir, const std::string& split) {
  for (const auto& row : ReadManifest((std::filesystem::path(dataset_dir) / "manifest.csv").string())) {
    if (row.split == split) return true;
  }
  return false;
}

}  // namespace

MDVAE_COMMAND(train, "train",
              "--data DATASET_DIR --out RUN_DIR [--config cpu] [--resume] [--epochs N]",
              "Train the Motion-DVAE prior on a dataset folder") {
  if (FLAGS_data.empty()) throw Error("--data", "a dataset folder is required");
  if (FLAGS_out.empty()) throw Error("--out", "a run folder is required");
  if (FLAGS_stride < 1) throw MakeError("--stride", "must be >= 1, got ", FLAGS_stride);
  const std::vector<double> train_speeds = ParseSpeeds(FLAGS_train_speeds);
  CheckSourceBalance(FLAGS_train_source_balance);
  // Resuming without --config continues with the run's own config.
  const std::filesystem::path run_config = std::filesystem::path(FLAGS_out) / "config.json";
  const bool config_given = !gflags::GetCommandLineFlagInfoOrDie("config").is_default;
  const DvaeConfig config = (FLAGS_resume && !config_given && std::filesystem::exists(run_config))
                                ? LoadDvaeConfig(run_config.string())
                                : LoadDvaeConfig(FLAGS_config);

  const DistributedOptions dist_options = DistributedOptionsFromEnvironment();
  std::unique_ptr<DistributedContext> dist;
  if (dist_options.world_size > 1) dist = std::make_unique<DistributedContext>(dist_options);
  const bool main_rank = dist_options.rank == 0;

  MotionDatasetOptions data_options;
  data_options.body_path = BodyPathFromFlags();
  data_options.window = config.window;
  data_options.stride = FLAGS_stride;
  data_options.max_windows = FLAGS_max_windows;
  // Rank 0 builds the window caches; the others read them afterwards.
  auto load = [&](const std::string& split) {
    MotionDatasetOptions o = data_options;
    o.split = split;
    if (split == "train") {
      o.speeds = train_speeds;
    } else {
      o.max_windows = 0;
    }
    return LoadMotionDataset(FLAGS_data, o);
  };
  MotionDataset train, val;
  const bool has_val = SplitHasTakes(FLAGS_data, "val");
  for (int pass = 0; pass < 2; ++pass) {
    if ((pass == 0) == main_rank) {
      train = load("train");
      if (has_val) val = load("val");
    }
    if (pass == 0 && dist) dist->Barrier();
  }
  if (main_rank) {
    LOG(INFO) << "train: " << train.size() << " windows from " << train.takes.size() << " takes"
              << (train.from_cache ? " (cached)" : "") << ", val: " << val.size() << " windows";
    if (!has_val) LOG(WARNING) << FLAGS_data << ": no 'val' takes; no validation and no best.npz";
  }

  StateToBody body;
  if (FLAGS_train_reg_weight > 0) {
    body = MakeBodyRegulariser(LoadBodyModelData(data_options.body_path), FLAGS_train_vertex_stride);
  }
  TrainerOptions options;
  options.run_dir = FLAGS_out;
  options.epochs = FLAGS_epochs;
  options.schedule_epochs = FLAGS_train_schedule_epochs;
  options.batch_size = FLAGS_batch_size;
  options.learning_rate = FLAGS_lr;
  options.seed = FLAGS_seed;
  options.resume = FLAGS_resume;
  options.resume_on_new_data = FLAGS_train_resume_new_data;
  options.progress = FLAGS_progress;
  options.time_budget_minutes = FLAGS_time_budget_minutes;
  options.max_steps = FLAGS_train_max_steps;
  options.reg_weight = FLAGS_train_reg_weight;
  options.adamax_beta2 = FLAGS_train_beta2;
  options.grad_clip_norm = FLAGS_train_grad_clip;
  options.kl_anneal_epochs_of_200 = FLAGS_train_kl_anneal;
  options.kl_max = FLAGS_train_kl_max;
  options.sample_latents = FLAGS_train_sample;
  options.mirror_probability = FLAGS_train_mirror;
  options.dropout = FLAGS_train_dropout;
  if (FLAGS_train_source_balance != 0.0) {
    std::vector<std::string> folders;
    for (const int64_t t : train.take_index) folders.push_back(TakeFolderLabel(train.take_sources[t]));
    options.window_weights = SourceBalanceWeights(folders, FLAGS_train_source_balance);
    if (main_rank) {
      std::map<std::string, std::pair<int64_t, double>> share;  // folder -> windows, expected draws
      for (size_t i = 0; i < folders.size(); ++i) {
        share[folders[i]].first += 1;
        share[folders[i]].second += options.window_weights[i];
      }
      for (const auto& [folder, s] : share) {
        LOG(INFO) << "source balance " << FLAGS_train_source_balance << ": " << folder << ", " << s.first
                  << " windows, " << 100.0 * s.second / folders.size() << " % of the draws";
      }
    }
  }

  InstallTrainingSignalHandlers();
  Trainer trainer(config, options, body, dist.get());
  const TrainResult r = trainer.Train(train.windows, val.windows);
  if (main_rank) {
    std::cout << "train: " << r.stop_reason << " at epoch " << r.progress.epoch << "/"
              << trainer.options().epochs << " (step " << r.progress.step << "); best val loss "
              << r.progress.best_val_loss << "; run folder " << FLAGS_out << "\n";
  }
  return 0;
}

}  // namespace mdvae::app
