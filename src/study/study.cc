#include "study/study.h"

#include <torch/torch.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/progress_bar.h"
#include "denoise/denoise.h"
#include "denoise/denoiser_checkpoint.h"
#include "denoise/observation.h"
#include "eval/eval_case.h"
#include "io_torch/npy_tensor.h"
#include "smpl/body_model.h"
#include "study/baseline_tuning.h"
#include "study/study_cell.h"
#include "study/study_clips.h"
#include "study/study_html_report.h"
#include "study/study_report.h"

namespace mdvae {
namespace {

namespace fs = std::filesystem;

struct ProtocolClips {
  NoiseProtocol protocol;
  std::vector<std::string> tune;  // clip paths of the tuning split
  std::vector<std::pair<std::string, std::string>> scored;  // (take, clip path) of the scored split
};

// What the cells share: the bodies and the model, loaded on first use.
class StudyResources {
 public:
  explicit StudyResources(const StudyOptions& o) : options_(o) {}
  const BodyModel& body() {
    if (!body_) body_ = std::make_unique<BodyModel>(BodyModel::Load(options_.body_path));
    return *body_;
  }
  // `mdvae corrupt` corrupts through a float64 body: the clips are made the same way.
  const BodyModel& corrupt_body() {
    if (!corrupt_body_) corrupt_body_ = std::make_unique<BodyModel>(BodyModel::Load(options_.body_path, torch::kFloat64));
    return *corrupt_body_;
  }
  const MotionDenoiser& model() {
    if (!model_) {
      model_ = LoadDenoiserFolder(options_.model_dir);
      if (model_.value()->config().observation == "smpl") {
        throw Error(options_.model_dir, "a study scores joint observations; this denoiser reads SMPL parameters");
      }
      CheckModelMatchesBody(*model_, body(), options_.model_dir);
    }
    return *model_;
  }
  BodyProvider provider() {
    return [this]() -> const BodyModel& { return body(); };
  }

 private:
  const StudyOptions& options_;
  std::unique_ptr<BodyModel> body_, corrupt_body_;
  std::optional<MotionDenoiser> model_;
};

// One line per failure; with a progress bar on the same stream, its line is cleared first (the
// bar redraws below on its next update).
void Fail(const std::string& text, StudySummary* summary, std::ostream& log, bool progress) {
  // LibTorch's errors carry a backtrace after their first line: the first line says it.
  const std::string line = text.substr(0, text.find('\n'));
  log << (progress ? "\r\033[K" : "") << "study: " << line << " (skipped)\n";
  summary->failures.push_back(line);
}

// (manifest index, take) of n takes spread evenly over the split (all when n is 0 or more
// than there are): a quick study then sees every kind of motion, not the split's first takes.
// The index is the take's place in the whole split, so its seed does not depend on n.
std::vector<std::pair<int64_t, std::string>> Spread(const std::vector<std::string>& takes, int64_t n) {
  const int64_t m = static_cast<int64_t>(takes.size());
  std::vector<std::pair<int64_t, std::string>> out;
  const int64_t count = n > 0 && n < m ? n : m;
  for (int64_t i = 0; i < count; ++i) {
    const int64_t k = i * m / count;
    out.emplace_back(k, takes[static_cast<size_t>(k)]);
  }
  return out;
}

// Stage 1: the clips of both splits, made once.
std::vector<ProtocolClips> PrepareClips(const StudyOptions& o, StudyResources* res, StudySummary* summary,
                                        std::ostream& log) {
  const std::vector<std::string> all_scored = SplitTakes(o.data_dir, o.split);
  const std::vector<std::string> all_tune = SplitTakes(o.data_dir, o.tune_split);
  const auto scored = Spread(all_scored, o.max_clips);
  const auto tune = Spread(all_tune, o.tune_clips);
  bool needs_tuning = false;
  for (const StudyMethod& m : o.methods) needs_tuning = needs_tuning || m.kind == StudyMethodKind::kBaseline;
  std::vector<ProtocolClips> out;
  const int64_t total = static_cast<int64_t>(o.protocols.size() * ((needs_tuning ? tune.size() : 0) + scored.size()));
  ProgressBar bar("study clips", total, o.progress, "clip");
  int64_t done = 0;
  for (NoiseProtocol p : o.protocols) {
    ProtocolClips pc{p, {}, {}};
    auto make = [&](const std::string& split, const std::string& take, int64_t index) -> std::string {
      const std::string path = StudyClipPath(o.study_dir, split, p, take);
      std::string made = path;
      try {
        const uint64_t seed = StudyClipSeed(o.seed, split == o.tune_split, p, index);
        if (MakeStudyClip(o.data_dir, take, res->corrupt_body(), p, o.noise, seed, o.fps, path)) ++summary->clips_made;
      } catch (const std::exception& e) {
        Fail(e.what(), summary, log, o.progress);
        made.clear();
      }
      ++done;
      bar.Update(done, done, NoiseProtocolName(p) + " " + split);
      return made;
    };
    if (needs_tuning) {
      for (const auto& [index, take] : tune) {
        const std::string path = make(o.tune_split, take, index);
        if (!path.empty()) pc.tune.push_back(path);
      }
    }
    for (const auto& [index, take] : scored) {
      const std::string path = make(o.split, take, index);
      if (!path.empty()) pc.scored.emplace_back(take, path);
    }
    out.push_back(std::move(pc));
  }
  bar.Finish("");
  return out;
}

// True when the cached rows are the grid's settings, in order.
bool SameGrid(const std::vector<TuningRow>& rows, const std::vector<BaselineParams>& grid) {
  if (rows.size() != grid.size()) return false;
  for (size_t k = 0; k < rows.size(); ++k) {
    if (rows[k].params != BaselineParamString(grid[k])) return false;
  }
  return true;
}

// Stage 2: each baseline's setting per protocol, from the cache or tuned now.
std::map<std::pair<NoiseProtocol, BaselineKind>, BaselineParams> TuneBaselines(
    const StudyOptions& o, const std::vector<ProtocolClips>& clips, std::vector<TuningRow>* table,
    StudySummary* summary, std::ostream& log) {
  torch::NoGradGuard no_grad;
  std::map<std::pair<NoiseProtocol, BaselineKind>, BaselineParams> chosen;
  int64_t baselines = 0, done = 0;
  for (const StudyMethod& m : o.methods) baselines += m.kind == StudyMethodKind::kBaseline ? 1 : 0;
  ProgressBar bar("study tuning", baselines * static_cast<int64_t>(clips.size()), o.progress && baselines > 0,
                  "baseline");
  for (const ProtocolClips& pc : clips) {
    const std::string protocol = NoiseProtocolName(pc.protocol);
    std::vector<TuningClip> loaded;  // read once per protocol, on first need
    bool read = false;
    for (const StudyMethod& m : o.methods) {
      if (m.kind != StudyMethodKind::kBaseline) continue;
      bar.Update(done, done, protocol + " " + m.name);  // done: the baselines finished before this one
      ++done;
      const std::string cache = (fs::path(o.study_dir) / "tuning" / protocol / (m.name + ".csv")).string();
      std::vector<TuningRow> rows;
      BaselineParams best;
      if (fs::exists(cache)) rows = ParseTuningCsv(ReadFileToString(cache), cache);
      if (!rows.empty() && SameGrid(rows, BaselineGrid(m.baseline, o.fps))) {
        best = ChosenParams(m.baseline, o.fps, rows, cache);
      } else {  // not tuned yet, or tuned over another grid
        if (!read) {
          for (const std::string& path : pc.tune) {
            try {
              const Observation obs = ReadObservation(path);
              if (!obs.gt_joints.defined()) throw Error(path, "no gt_joints");
              loaded.push_back({obs.joints, obs.mask, obs.gt_joints, obs.fps});
            } catch (const std::exception& e) {
              Fail(e.what(), summary, log, o.progress);
            }
          }
          read = true;
        }
        try {
          rows = TuneBaseline(m.baseline, protocol, loaded, &best);
        } catch (const Error& e) {
          Fail(e.what(), summary, log, o.progress);  // its cells then fail with "not tuned"
          continue;
        }
        fs::create_directories(fs::path(cache).parent_path());
        WriteFileAtomically(cache, FormatTuningCsv(rows));
      }
      table->insert(table->end(), rows.begin(), rows.end());
      chosen[{pc.protocol, m.baseline}] = best;
    }
  }
  bar.Update(done, done, "");
  if (baselines > 0) bar.Finish("");
  return chosen;
}

// The evaluate row a method is scored on.
const char* RowOf(const StudyMethod& m) {
  switch (m.kind) {
    case StudyMethodKind::kNoisyInput: return kRowNoisyInput;
    case StudyMethodKind::kDenoise: return kRowExportedMotion;
    case StudyMethodKind::kBaseline: return kRowFusedJoints;
  }
  return kRowFusedJoints;
}

DenoiseOptions MethodDenoiseOptions(const StudyOptions& o, const StudyMethod& m) {
  DenoiseOptions d = o.denoise;
  d.mode = m.mode;
  if (m.mode == DenoiseMode::kOptimize) {
    d.latent_fit.solver.max_num_iterations = m.iterations;
    d.latent_fit.log = false;
  }
  if (m.mode == DenoiseMode::kFinetuneClip) d.finetune_clip.iterations = m.iterations;
  return d;
}

// Runs the method on the clip and writes its prediction (wall time as runtime_s, which is
// what evaluate's runtime column reads); returns the CPU seconds. The noisy input has none.
double Predict(const StudyOptions& o, const StudyMethod& m, const BaselineParams* params, const std::string& clip,
               const std::string& pred, StudyResources* res) {
  const Observation obs = ReadObservation(clip);
  fs::create_directories(fs::path(pred).parent_path());
  if (m.kind == StudyMethodKind::kDenoise) {
    const MotionDenoiser& model = res->model();
    const DenoiseOptions d = MethodDenoiseOptions(o, m);
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    DenoiseResult r = Denoise(model, res->body(), obs, clip, d);
    const double cpu_s = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    r.runtime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteDenoiseResult(pred, r);
    return cpu_s;
  }
  torch::NoGradGuard no_grad;
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  const torch::Tensor joints = RunBaseline(*params, obs.joints, obs.mask, obs.fps);
  const double cpu_s = static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Npz npz;
  npz.Set("joints", joints);
  npz.Set("fps", torch::tensor(obs.fps, torch::kFloat64));
  npz.Set("runtime_s", torch::tensor(wall, torch::kFloat64));
  npz.Set("cpu_s", torch::tensor(cpu_s, torch::kFloat64));
  WriteNpz(pred, npz);
  return cpu_s;
}

// One cell: predict (unless the noisy input), then score with evaluate's own functions.
StudyCell ComputeCell(const StudyOptions& o, const StudyMethod& m, const BaselineParams* params,
                      const std::string& protocol, const std::string& take, const std::string& clip,
                      StudyResources* res) {
  StudyCell cell;
  cell.protocol = protocol, cell.clip = take, cell.method = m.name;
  if (params) cell.params = BaselineParamString(*params);
  cell.threads = torch::get_num_threads();
  std::string pred = clip;
  double cpu_s = NAN;
  if (m.kind != StudyMethodKind::kNoisyInput) {
    pred = StudyPredictionPath(o.study_dir, protocol, m.name, take);
    cpu_s = Predict(o, m, params, clip, pred, res);
  }
  torch::NoGradGuard no_grad;
  const EvalCase c = LoadEvalCase(clip, pred, "", res->provider());
  const std::vector<ReportRow> rows = ScoreEvalCase(c, res->provider(), o.contact);
  const std::string label = RowOf(m);
  const ReportRow *all = nullptr, *observed = nullptr, *gt = nullptr;
  for (const ReportRow& r : rows) {
    if (r.label == label) all = &r;
    if (r.label == label + kObservedEntriesSuffix) observed = &r;
    if (r.label == kRowGroundTruth) gt = &r;
  }
  if (!all || !gt) throw MakeError(pred, "no '", label, "' row to score");
  SetCellMetrics(all->metrics, observed ? observed->metrics : all->metrics, gt->metrics, &cell);
  if (std::isfinite(cpu_s) && cell.frames > 0) cell.cpu_ms_per_frame = 1000.0 * cpu_s / static_cast<double>(cell.frames);
  return cell;
}

// What a study folder's results depend on, beyond the clip and the method of a cell: a
// folder made with other settings would mix cached results of two studies, so it is refused.
// --max_clips and --methods may change between runs (cells are per clip and method).
std::string SettingsKey(const StudyOptions& o) {
  std::ostringstream s;
  s.precision(17);
  const NoiseOptions& n = o.noise;
  const DenoiseOptions& d = o.denoise;
  s << "data " << fs::absolute(o.data_dir).lexically_normal().string() << "\nsplit " << o.split << "\ntune_split "
    << o.tune_split << "\ntune_clips " << o.tune_clips << "\nseed " << o.seed << "\nfps " << o.fps << "\nmodel "
    << (o.model_dir.empty() ? "" : fs::absolute(o.model_dir).lexically_normal().string()) << "\nbody "
    << fs::absolute(o.body_path).lexically_normal().string() << "\nnoise " << n.joint_sigma << " "
    << n.pose_target_error << " " << n.pose_trans_ratio << " " << n.pose_tolerance << " " << n.jitter_std << " "
    << n.jitter_rho << " " << n.spike_rate << " " << n.spike_min << " " << n.spike_max << " " << n.drop_frame_rate << " "
    << n.drop_run_min << " " << n.drop_run_max << " " << n.drop_joint_rate << "\ncontact " << o.contact.height_margin
    << " " << o.contact.max_vertical_speed << "\ndenoise stride " << d.stride << " line_search "
    << LineSearchDirectionName(d.latent_fit.solver.line_search_direction_type) << " lbfgs_rank "
    << d.latent_fit.solver.max_lbfgs_rank << " finetune_lr " << d.finetune_clip.learning_rate << " export_fit "
    << d.export_fit.enabled << "\n";
  return s.str();
}

// Writes STUDY_DIR/settings.txt on the first run; later runs must match it.
void CheckSettings(const StudyOptions& o) {
  const std::string path = (fs::path(o.study_dir) / "settings.txt").string();
  const std::string key = SettingsKey(o);
  if (!fs::exists(path)) {
    WriteFileAtomically(path, key);
    return;
  }
  const std::string old = ReadFileToString(path);
  if (old == key) return;
  std::istringstream a(old), b(key);
  std::string la, lb;
  while (std::getline(a, la) && std::getline(b, lb) && la == lb) {
  }
  throw MakeError(path, "this study was made with other settings ('", la, "', now '", lb,
                  "'): use another folder, or delete this one to start again");
}

std::string Heading(const StudyOptions& o, const std::vector<ProtocolClips>& clips) {
  std::ostringstream s;
  s << "# Study\n\nDataset `" << o.data_dir << "`, scored on split `" << o.split << "`";
  if (!clips.empty()) s << " (" << clips.front().scored.size() << " clips per protocol)";
  if (!clips.empty() && !clips.front().tune.empty()) {
    s << ", baselines tuned on split `" << o.tune_split << "` (" << clips.front().tune.size() << " clips)";
  }
  s << "; clips at " << o.fps << " Hz, seed " << o.seed << "; LibTorch threads " << torch::get_num_threads();
  if (!o.model_dir.empty()) s << "; model `" << o.model_dir << "`";
  s << ".\nMeans over clips (each column over the clips where it is defined). Denoise methods are scored on "
       "their exported motion, baselines on their joints; \"observed\" counts only the entries the noisy "
       "input has; \"Pareto\" marks the front of wall time against MPJPE.\n";
  return s.str();
}

}  // namespace

void StudyOptions::Validate() const {
  if (data_dir.empty()) throw Error("--data", "a dataset folder is required");
  if (!fs::is_directory(data_dir)) throw Error(data_dir, "no such folder");
  if (study_dir.empty()) throw Error("-o", "a study folder is required");
  if (methods.empty()) throw Error("--methods", "no method given");
  if (protocols.empty()) throw Error("--protocols", "no protocol given");
  if (split == tune_split) throw MakeError("--split", "the scored split and the tuning split are both '", split, "'");
  if (max_clips < 0 || tune_clips < 0 || max_new_cells < 0) throw Error("--max_clips", "counts must be >= 0");
  if (report.view_clips < 0) throw MakeError("--study_view_clips", "must be >= 0, got ", report.view_clips);
  if (report.view_max_frames < 1) {
    throw MakeError("--study_view_max_frames", "must be >= 1, got ", report.view_max_frames);
  }
  if (!(fps > 0)) throw MakeError("--corrupt_fps", "must be > 0, got ", fps);
  if (NeedsModel(methods) && model_dir.empty()) throw Error("--model", "the denoise methods need a denoiser folder");
  ValidateNoiseOptions(noise);
  denoise.Validate("study");
}

std::string StudySummary::OneLine() const {
  std::ostringstream s;
  s << "study: " << cells_computed << " cell(s) computed, " << cells_reused << " reused from the cache, "
    << cells_failed << " failed of " << cells_total << "; " << clips_made << " clip(s) made; "
    << FormatDuration(seconds) << (stopped_early ? " (stopped at --study_max_new_cells: rerun to continue)" : "");
  return s.str();
}

void RunStudy(const StudyOptions& o, StudySummary* summary, std::ostream& log) {
  const auto start = std::chrono::steady_clock::now();
  o.Validate();
  *summary = StudySummary{};
  fs::create_directories(o.study_dir);
  CheckSettings(o);
  // What writes killed midway left behind, in every folder of the study.
  RemoveStaleTemporaries(o.study_dir);
  for (const auto& e : fs::recursive_directory_iterator(o.study_dir)) {
    if (e.is_directory()) RemoveStaleTemporaries(e.path().string());
  }
  // No NoGradGuard over the whole study: finetune-clip trains a copy of the denoiser inside
  // Denoise (and fails under a caller's NoGradGuard); the filters and the scoring take their own.
  StudyResources res(o);
  if (NeedsModel(o.methods)) res.model();  // an unusable model stops the study before any work
  const std::vector<ProtocolClips> clips = PrepareClips(o, &res, summary, log);
  std::vector<TuningRow> tuning;
  const auto chosen = TuneBaselines(o, clips, &tuning, summary, log);

  for (const ProtocolClips& pc : clips) summary->cells_total += static_cast<int64_t>(pc.scored.size() * o.methods.size());
  ProgressBar bar("study", summary->cells_total, o.progress, "cell");
  std::vector<StudyCell> cells;
  int64_t done = 0;
  for (const ProtocolClips& pc : clips) {
    const std::string protocol = NoiseProtocolName(pc.protocol);
    for (const auto& [take, clip] : pc.scored) {
      for (const StudyMethod& m : o.methods) {
        if (summary->stopped_early) break;
        const std::string cache = (fs::path(o.study_dir) / "cells" / protocol / m.name / (take + ".csv")).string();
        try {
          const BaselineParams* params = nullptr;
          if (m.kind == StudyMethodKind::kBaseline) {
            const auto it = chosen.find({pc.protocol, m.baseline});
            if (it == chosen.end()) throw Error(m.name, "not tuned (no usable validation clip)");
            params = &it->second;
          }
          // A cached cell counts when it ran the setting tuned now (a new grid may choose another).
          std::optional<StudyCell> cached;
          if (fs::exists(cache)) {
            cached = ReadStudyCellFile(cache);
            if (params && cached->params != BaselineParamString(*params)) cached.reset();
          }
          if (cached) {
            cells.push_back(*cached);
            ++summary->cells_reused;
          } else if (o.max_new_cells > 0 && summary->cells_computed >= o.max_new_cells) {
            summary->stopped_early = true;
            break;
          } else {
            const StudyCell cell = ComputeCell(o, m, params, protocol, take, clip, &res);
            fs::create_directories(fs::path(cache).parent_path());
            WriteStudyCellFile(cache, cell);
            // The CSV holds what the cache holds (so a resumed study's CSV is the same).
            cells.push_back(ReadStudyCellFile(cache));
            ++summary->cells_computed;
          }
        } catch (const std::exception& e) {
          ++summary->cells_failed;
          Fail(protocol + " " + m.name + " " + take + ": " + e.what(), summary, log, o.progress);
        }
        ++done;
        bar.Update(done, done, protocol + " " + m.name);
      }
    }
  }
  bar.Finish("");
  if (!summary->stopped_early) {
    const std::string heading = Heading(o, clips);
    summary->reports = WriteStudyReports(o.study_dir, cells, tuning, heading);
    summary->reports.push_back(WriteStudyHtmlReport(o.study_dir, o.split, cells, tuning, heading, o.report, log));
  }
  summary->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace mdvae
