// An accuracy-versus-speed study in one call, as Ceres's one Solve: every method (denoise
// modes with their iteration budgets, the classical baselines, the noisy input) on the same
// seeded noisy clips, each clip x method scored as `mdvae evaluate` scores it, the baselines
// tuned on the validation split first. Stages:
//   PrepareClips    the noisy clips of both splits, made once (study/study_clips.h)
//   TuneBaselines   each baseline's grid on the tuning split (study/baseline_tuning.h), cached
//   RunCells        protocol x clip x method; each cell's prediction and scores cached
//                   (study/study_cell.h), so a killed study resumes where it stopped
//   WriteReports    study.csv, summary.md, tuning.csv, SVG plots (study/study_report.h) and
//                   report.html, the tables, plots and a 3D viewer of chosen clips in one page
//                   (study/study_html_report.h)
// Folder layout (docs/study.md): STUDY_DIR/clips/<split>/<protocol>/<take>.npz,
// STUDY_DIR/tuning/<protocol>/<baseline>.csv, STUDY_DIR/predictions/<protocol>/<method>/<take>.npz,
// STUDY_DIR/cells/<protocol>/<method>/<take>.csv and the reports at the top.
// A clip or cell that fails (unreadable take, corrupt clip, a failed solve) is reported in
// one line and skipped; the rest of the study goes on.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "denoise/denoise_options.h"
#include "eval/foot_skating.h"
#include "eval/noise_protocols.h"
#include "study/study_html_report.h"
#include "study/study_method.h"

namespace mdvae {

struct StudyOptions {
  std::string data_dir;   // a dataset folder of `mdvae build-dataset` (manifest.csv + takes)
  std::string study_dir;  // created; everything is written under it
  std::string model_dir;  // the denoiser (needed only when a denoise method is studied)
  std::string body_path;  // SMPL-family body model
  std::string split = "test";       // where the methods are scored
  std::string tune_split = "val";   // where the baselines are tuned (never the scored split)
  std::vector<NoiseProtocol> protocols = {NoiseProtocol::kJointsGaussian, NoiseProtocol::kEstimator};
  std::vector<StudyMethod> methods;
  NoiseOptions noise;      // the protocols' settings (`corrupt`'s defaults)
  double fps = 30.0;       // clips are resampled to this rate first (`corrupt --corrupt_fps`)
  uint64_t seed = 3000;    // study/study_clips.h's seed rule
  int64_t max_clips = 0;   // > 0: only N takes of the split, spread evenly over it (manifest order)
  int64_t tune_clips = 0;  // > 0: only N takes of the tuning split, likewise; 0: all of them
  int64_t max_new_cells = 0;  // > 0: stop after computing this many cells (rerun to continue)
  DenoiseOptions denoise;     // the denoise methods' settings; mode and budget set per method
  FootContactOptions contact;
  bool progress = true;       // progress bar with ETA on stderr
  StudyHtmlReportOptions report;  // report.html's viewer: how many clips, how many frames each

  // Throws mdvae::Error("<flag-like name>: ...") for missing folders, no method or protocol,
  // the tuning split equal to the scored split, or bad counts (report.view_clips < 0 and
  // report.view_max_frames < 1 among them).
  void Validate() const;
};

struct StudySummary {
  int64_t clips_made = 0;      // noisy clips written this run
  int64_t cells_total = 0;
  int64_t cells_computed = 0;  // this run
  int64_t cells_reused = 0;    // read from the cache
  int64_t cells_failed = 0;
  bool stopped_early = false;  // max_new_cells reached: no reports written
  std::vector<std::string> failures;  // one line each
  std::vector<std::string> reports;   // files written
  double seconds = 0;

  std::string OneLine() const;
};

// Runs the study. Failure lines go to `log` as they happen (and into the summary). Throws
// mdvae::Error only for what stops the whole study (bad options, no manifest, an unloadable
// model or body).
void RunStudy(const StudyOptions& options, StudySummary* summary, std::ostream& log);

}  // namespace mdvae
