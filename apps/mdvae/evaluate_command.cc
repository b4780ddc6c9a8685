// mdvae evaluate: scores denoised motions against ground truth (metrics in
// docs/evaluation.md): rows "ground truth", "exported motion", "fused joints", "decoded params",
// "decoded joints", "noisy input" and "exported vs fused joints"; a markdown table on stdout,
// -o REPORT writes REPORT.csv + REPORT.md.
#include <ATen/Parallel.h>
#include <gflags/gflags.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>

#include "command.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common_flags.h"
#include "common/blas_threads.h"
#include "eval/eval_case.h"
#include "eval/eval_report.h"
#include "eval/fast_windows.h"
#include "smpl/body_model.h"

DEFINE_string(gt, "", "evaluate: ground truth .npz (observation, AMASS sequence or joints) or folder");
DEFINE_string(pred, "", "evaluate: prediction .npz (denoise output or AMASS sequence) or folder");
DEFINE_double(eval_contact_height, 0.05, "evaluate: foot contact: metres above the joint's lowest height");
DEFINE_double(eval_contact_vspeed, 0.10, "evaluate: foot contact: largest vertical speed (m/s)");
DEFINE_double(eval_fast_fraction, 0.0,
              "evaluate: also score the fastest fraction of all windows by ground-truth joint speed, rows "
              "'<label> (fastest N% windows)' (0: off; e.g. 0.1)");
DEFINE_int32(eval_fast_frames, 30, "evaluate: window length in frames for --eval_fast_fraction");
// --noisy is defined by finetune_command.cc (same name, a file or folder of observations).

namespace mdvae::app {

MDVAE_COMMAND(evaluate, "evaluate", "--gt GT.npz|DIR --pred PRED.npz|DIR [--noisy NOISY.npz|DIR] [-o REPORT]",
              "Score predictions against ground truth (MPJPE, PA-MPJPE, V2V, accel, skating)") {
  if (FLAGS_gt.empty()) throw Error("--gt", "a ground-truth file or folder is required");
  if (FLAGS_pred.empty()) throw Error("--pred", "a prediction file or folder is required");
  if (!args.empty()) throw Error("evaluate", "unexpected argument '" + args[0] + "'");
  namespace fs = std::filesystem;
  for (const std::string& p : {FLAGS_gt, FLAGS_pred, FLAGS_noisy}) {
    if (!p.empty() && !fs::exists(p)) throw Error(p, "no such file or folder");
  }
  FootContactOptions contact;
  contact.height_margin = FLAGS_eval_contact_height;
  contact.max_vertical_speed = FLAGS_eval_contact_vspeed;
  if (!(contact.height_margin > 0) || !(contact.max_vertical_speed > 0)) {
    throw Error("--eval_contact_height", "contact thresholds must be positive");
  }
  const bool fast = FLAGS_eval_fast_fraction != 0.0;
  FastWindowOptions fast_options;
  fast_options.fraction = FLAGS_eval_fast_fraction;
  fast_options.frames = FLAGS_eval_fast_frames;
  if (fast) fast_options.Validate("--eval_fast_fraction");
  // Loaded on first use (joint-only files need no body), once, from any worker thread.
  std::unique_ptr<BodyModel> body;
  std::once_flag body_once;
  const BodyProvider provider = [&]() -> const BodyModel& {
    std::call_once(body_once, [&] { body = std::make_unique<BodyModel>(BodyModel::Load(BodyPathFromFlags())); });
    return *body;
  };

  const bool folders = fs::is_directory(FLAGS_pred);
  if (folders != fs::is_directory(FLAGS_gt) || (!FLAGS_noisy.empty() && folders != fs::is_directory(FLAGS_noisy))) {
    throw Error("--gt", "--gt, --pred (and --noisy) must be all files or all folders");
  }
  std::vector<EvalFiles> files;
  if (folders) {
    files = MatchEvalFiles(FLAGS_gt, FLAGS_pred, FLAGS_noisy);
  } else {
    files.push_back({fs::path(FLAGS_pred).filename().string(), FLAGS_gt, FLAGS_pred, FLAGS_noisy});
  }
  if (!FLAGS_o.empty()) {
    const std::string base = ReportBasePath(FLAGS_o);
    for (const EvalFiles& f : files) {
      CheckNotAnInput(base + ".csv", {f.gt, f.pred, f.noisy});
      CheckNotAnInput(base + ".md", {f.gt, f.pred, f.noisy});
    }
  }

  // Files are independent: scored side by side on the intra-op threads (each one's torch ops
  // then run inline), with one BLAS thread each so the two pools do not oversubscribe.
  // 156 files of the shared corpus's val split: 58 s in one thread (measured 2026-12-15).
  torch::NoGradGuard no_grad;
  const int64_t count = static_cast<int64_t>(files.size());
  std::vector<std::vector<ReportRow>> per_file(files.size());
  std::vector<std::vector<EvalWindow>> windows(files.size());
  if (count > 1) SetBlasThreads(1);
  at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
    torch::NoGradGuard worker_no_grad;  // thread-local
    for (int64_t k = begin; k < end; ++k) {
      const EvalFiles& f = files[k];
      const EvalCase c = LoadEvalCase(f.gt, f.pred, f.noisy, provider);
      per_file[k] = ScoreEvalCase(c, provider, contact);
      if (fast) windows[k] = CaseWindows(c, static_cast<size_t>(k), fast_options.frames);
    }
  });
  std::vector<ReportRow> rows;
  for (const auto& r : per_file) rows.insert(rows.end(), r.begin(), r.end());
  if (fast) {
    // The fastest windows are known only once every file's speeds are: the files holding
    // them are read again rather than all kept in memory.
    std::vector<EvalWindow> all;
    for (const auto& w : windows) all.insert(all.end(), w.begin(), w.end());
    std::vector<std::vector<EvalWindow>> chosen(files.size());
    for (const EvalWindow& w : FastestWindows(std::move(all), fast_options.fraction)) {
      chosen[w.case_index].push_back(w);
    }
    std::vector<std::vector<ReportRow>> fast_rows(files.size());
    at::parallel_for(0, count, 1, [&](int64_t begin, int64_t end) {
      torch::NoGradGuard worker_no_grad;
      for (int64_t k = begin; k < end; ++k) {
        if (chosen[k].empty()) continue;
        const EvalFiles& f = files[k];
        fast_rows[k] = ScoreFastWindows(LoadEvalCase(f.gt, f.pred, f.noisy, provider), chosen[k], fast_options,
                                        provider, contact);
      }
    });
    for (const auto& r : fast_rows) rows.insert(rows.end(), r.begin(), r.end());
  }
  if (folders) {
    const std::vector<ReportRow> mean = MeanRows(rows);
    rows.insert(rows.end(), mean.begin(), mean.end());
  }
  std::cout << FormatMarkdownReport(rows);
  if (!FLAGS_o.empty()) {
    WriteReportFiles(FLAGS_o, rows);
    std::cerr << "evaluate: wrote the report beside " << FLAGS_o << " (.csv, .md)\n";
  }
  return 0;
}

}  // namespace mdvae::app
