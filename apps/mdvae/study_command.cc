// mdvae study: accuracy against speed in one command (study/study.h, docs/study.md). Every
// method (denoise modes with iteration budgets, the classical baselines tuned on the
// validation split, the noisy input) on the same seeded noisy clips of a dataset, scored as
// `evaluate` scores them; results cached per clip x method so a killed study resumes.
#include <gflags/gflags.h>

#include <iostream>

#include "command.h"
#include "common/csv_line.h"
#include "common/error.h"
#include "common_flags.h"
#include "export_fit_flags.h"
#include "noise_flags.h"
#include "study/study.h"

DEFINE_string(split, "test", "study: the dataset split the methods are scored on");
DEFINE_string(study_tune_split, "val", "study: the split the baselines are tuned on (never the scored one)");
DEFINE_string(protocols, "joints-gaussian,estimator", "study: noise protocols, comma-separated");
DEFINE_string(methods, "noisy,regression,baselines",
              "study: methods, comma-separated: noisy, regression, optimize:N, finetune-clip:N (a bare number "
              "continues the budgets: optimize:1,3,10), gaussian, savgol, one-euro, butterworth, kalman, baselines");
DEFINE_int32(max_clips, 0, "study: score only the first N clips of the split (0: all)");
DEFINE_int32(study_tune_clips, 0, "study: tune on N clips spread over the tuning split (0: all)");
DEFINE_int32(study_seed, 3000, "study: seed base of the noisy clips (3000: scripts/make-noisy-corpus.sh's files)");
DEFINE_int32(study_view_clips, 2,
             "study: clips per protocol shown in report.html's 3D viewer, spread over the scored clips (0: no "
             "viewer)");
DEFINE_int32(study_view_max_frames, 300, "study: report.html shows each viewed clip's first N frames");
DEFINE_int32(study_max_new_cells, 0,
             "study: stop after computing this many clip x method cells (0: no limit); rerun to continue");
// `corrupt`'s protocol flags (corrupt_command.cc), `evaluate`'s contact thresholds
// (evaluate_command.cc) and `denoise`'s solver flags (denoise_command.cc) apply here too.
DECLARE_string(data);  // train_command.cc: a dataset folder
DECLARE_double(corrupt_fps);
DECLARE_double(eval_contact_height);
DECLARE_double(eval_contact_vspeed);
DECLARE_int32(denoise_stride);
DECLARE_string(opt_line_search);
DECLARE_int32(opt_lbfgs_memory);
DECLARE_double(finetune_clip_lr);

namespace mdvae::app {
namespace {

std::vector<NoiseProtocol> ParseProtocols(const std::string& list) {
  std::vector<NoiseProtocol> out;
  for (const std::string& name : SplitFlagList(list)) {
    const NoiseProtocol p = ParseNoiseProtocol(name);
    bool seen = false;
    for (NoiseProtocol q : out) seen = seen || q == p;
    if (!seen) out.push_back(p);
  }
  if (out.empty()) throw Error("--protocols", "no protocol given");
  return out;
}


}  // namespace

MDVAE_COMMAND(study, "study",
              "--data DATASET_DIR -o STUDY_DIR [--split test] [--protocols P,...] [--methods M,...] "
              "[--model MODEL_DIR] [--max_clips N]",
              "Accuracy against speed: denoise modes and tuned classical baselines on the same noisy clips") {
  if (!args.empty()) throw Error("study", "unexpected argument '" + args[0] + "'");
  StudyOptions o;
  o.data_dir = FLAGS_data;
  o.study_dir = FLAGS_o;
  o.model_dir = FLAGS_model;
  o.split = FLAGS_split;
  o.tune_split = FLAGS_study_tune_split;
  o.protocols = ParseProtocols(FLAGS_protocols);
  o.methods = ParseStudyMethods(FLAGS_methods, "--methods");
  o.noise = NoiseOptionsFromFlags();
  o.fps = FLAGS_corrupt_fps;
  if (FLAGS_study_seed < 0) throw MakeError("--study_seed", "must be >= 0, got ", FLAGS_study_seed);
  o.seed = static_cast<uint64_t>(FLAGS_study_seed);
  o.max_clips = FLAGS_max_clips;
  o.tune_clips = FLAGS_study_tune_clips;
  o.max_new_cells = FLAGS_study_max_new_cells;
  o.contact.height_margin = FLAGS_eval_contact_height;
  o.contact.max_vertical_speed = FLAGS_eval_contact_vspeed;
  if (!(o.contact.height_margin > 0) || !(o.contact.max_vertical_speed > 0)) {
    throw Error("--eval_contact_height", "contact thresholds must be positive");
  }
  if (FLAGS_denoise_stride < 1) throw MakeError("--denoise_stride", "must be >= 1, got ", FLAGS_denoise_stride);
  o.denoise.stride = FLAGS_denoise_stride;
  o.denoise.latent_fit.solver.line_search_direction_type =
      ParseLineSearchDirection(FLAGS_opt_line_search, "--opt_line_search");
  if (FLAGS_opt_lbfgs_memory < 1) throw MakeError("--opt_lbfgs_memory", "must be >= 1, got ", FLAGS_opt_lbfgs_memory);
  o.denoise.latent_fit.solver.max_lbfgs_rank = FLAGS_opt_lbfgs_memory;
  o.denoise.finetune_clip.learning_rate = FLAGS_finetune_clip_lr;
  o.denoise.export_fit = ExportFitOptionsFromFlags();
  o.progress = FLAGS_progress;
  o.report.view_clips = FLAGS_study_view_clips;
  o.report.view_max_frames = FLAGS_study_view_max_frames;
  o.Validate();
  o.body_path = BodyPathFromFlags();

  StudySummary summary;
  RunStudy(o, &summary, std::cerr);
  std::cout << summary.OneLine() << "\n";
  for (const std::string& path : summary.reports) std::cout << "study: wrote " << path << "\n";
  return 0;
}

}  // namespace mdvae::app
