#include "eval/eval_case.h"

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "eval/internal/finite_points.h"
#include "io_torch/npy_tensor.h"
#include "motion/motion_sequence.h"
#include "motion/resample.h"
#include "smpl/body_model.h"
#include "kernels/joint_names.h"

namespace mdvae {

const char* const kRowGroundTruth = "ground truth";
const char* const kRowExportedMotion = "exported motion";
const char* const kRowFusedJoints = "fused joints";
const char* const kRowDecodedParams = "decoded params";
const char* const kRowDecodedJoints = "decoded joints";
const char* const kRowNoisyInput = "noisy input";
const char* const kRowExportedVsFused = "exported vs fused joints";
const char* const kObservedEntriesSuffix = " (observed entries)";

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// A [N,J>=22,3] joints key as [N,22,3] float64, `mask` [N,22] applied (0 -> NaN).
torch::Tensor ReadJoints(const Npz& npz, const std::string& key, bool apply_mask) {
  torch::Tensor j = npz.Tensor(key).to(torch::kFloat64);
  if (j.dim() != 3 || j.size(2) != 3 || j.size(1) < kNumBodyJoints) {
    std::string shape;
    for (int64_t d = 0; d < j.dim(); ++d) shape += (d ? "," : "") + std::to_string(j.size(d));
    throw Error(npz.path(), "'" + key + "' has shape [" + shape +
                                "], expected [N,22,3] (or more joints in SMPL order)");
  }
  j = j.narrow(1, 0, kNumBodyJoints).contiguous();
  if (apply_mask && npz.Has("mask")) {
    const torch::Tensor mask = npz.Tensor("mask");
    if (mask.dim() != 2 || mask.size(0) != j.size(0) || mask.size(1) < kNumBodyJoints) {
      throw Error(npz.path(), "'mask' must be [N,22] like 'joints'");
    }
    j = torch::where(mask.narrow(1, 0, kNumBodyJoints).ne(0).unsqueeze(-1), j,
                     torch::scalar_tensor(kNaN, torch::kFloat64));
  }
  return j;
}

double ReadFps(const Npz& npz) {
  for (const char* key : {"fps", "mocap_framerate", "mocap_frame_rate"}) {
    if (npz.Has(key)) return npz.Get(key).ScalarAsDouble(npz.path() + ": key '" + key + "'");
  }
  return kNaN;
}

bool IsAmass(const Npz& npz) {
  return npz.Has("trans") && (npz.Has("poses") || (npz.Has("root_orient") && npz.Has("pose_body")));
}

void CheckFrames(const MotionSource& m, int64_t frames, const std::string& file, const std::string& what,
                 const std::string& gt_path) {
  if (m.joints.size(0) != frames) {
    throw MakeError(file, what, " has ", m.joints.size(0), " frames but the ground truth ", gt_path,
                    " has ", frames);
  }
}

}  // namespace

EvalCase LoadEvalCase(const std::string& gt_path, const std::string& pred_path,
                      const std::string& noisy_path, const BodyProvider& body) {
  const Npz pred = ReadNpz(pred_path);
  const Npz gt = ReadNpz(gt_path);
  EvalCase c;
  c.name = std::filesystem::path(pred_path).filename().string();
  c.runtime_s = pred.Has("runtime_s") ? pred.Get("runtime_s").ScalarAsDouble(pred_path + ": key 'runtime_s'")
                : pred.Has("seconds") ? pred.Get("seconds").ScalarAsDouble(pred_path + ": key 'seconds'")
                                      : kNaN;

  // Prediction rows first: their frame count and rate decide how an AMASS GT is resampled.
  std::vector<std::pair<std::string, MotionSource>> pred_rows;
  MotionSource exported;
  exported.params = ReadSmplParams(pred);
  if (exported.params.defined()) {
    exported.joints = PosedJoints(exported.params, body());
    pred_rows.push_back({kRowExportedMotion, exported});
  }
  if (pred.Has("joints")) pred_rows.push_back({kRowFusedJoints, {ReadJoints(pred, "joints", false), {}}});
  MotionSource decoded;
  decoded.params = ReadSmplParams(pred, "decoded_");
  if (decoded.params.defined()) {
    if (!decoded.params.betas.numel() && exported.params.defined()) decoded.params.betas = exported.params.betas;
    decoded.joints = PosedJoints(decoded.params, body());
    pred_rows.push_back({kRowDecodedParams, decoded});
  }
  if (pred.Has("decoded_joints")) {
    pred_rows.push_back({kRowDecodedJoints, {ReadJoints(pred, "decoded_joints", false), {}}});
  }
  if (pred_rows.empty()) {
    throw Error(pred_path, "no prediction (expected 'joints', 'decoded_joints' or poses/trans)");
  }
  const int64_t pred_frames = pred_rows.front().second.joints.size(0);
  const double pred_fps = ReadFps(pred);

  if (gt.Has("gt_joints")) {
    c.gt.joints = ReadJoints(gt, "gt_joints", false);
    c.gt.params = ReadSmplParams(gt, "gt_");
    c.fps = ReadFps(gt);
  } else if (IsAmass(gt)) {
    MotionSequence seq = ReadAmass(gt_path);
    const double target = std::isfinite(pred_fps) ? pred_fps : kDefaultTargetFps;
    const bool resample = std::isfinite(pred_fps) ? std::abs(seq.fps - pred_fps) > 1e-6
                                                  : seq.num_frames() != pred_frames &&
                                                        std::abs(seq.fps - target) > 1e-6;
    if (resample) seq = ResampleSequence(seq, target);
    c.gt.params = ParamsFromSequence(seq);
    c.gt.joints = PosedJoints(c.gt.params, body());
    c.fps = seq.fps;
  } else if (gt.Has("joints")) {
    c.gt.joints = ReadJoints(gt, "joints", true);
    c.fps = ReadFps(gt);
  } else {
    throw Error(gt_path, "no ground truth (expected 'gt_joints', an AMASS sequence or 'joints')");
  }
  if (!std::isfinite(c.fps)) c.fps = std::isfinite(pred_fps) ? pred_fps : kDefaultTargetFps;
  if (!(c.fps > 0)) throw MakeError(gt_path, "frame rate must be positive, got ", c.fps);
  const int64_t frames = c.gt.joints.size(0);
  if (c.gt.params.defined() && c.gt.params.num_frames() != frames) {
    throw MakeError(gt_path, "'gt_poses' has ", c.gt.params.num_frames(), " frames but 'gt_joints' has ", frames);
  }

  for (auto& [label, m] : pred_rows) {
    CheckFrames(m, frames, pred_path,
                label == kRowFusedJoints    ? "'joints'"
                : label == kRowExportedMotion ? "the exported motion"
                                              : "the decoded motion",
                gt_path);
    c.rows.push_back({label, m});
  }
  bool has_noisy = true;
  if (!noisy_path.empty()) {
    const Npz noisy = ReadNpz(noisy_path);
    MotionSource m{ReadJoints(noisy, "joints", true), ReadSmplParams(noisy)};
    CheckFrames(m, frames, noisy_path, "'joints'", gt_path);
    c.rows.push_back({kRowNoisyInput, m});
  } else if (gt.Has("gt_joints") && gt.Has("joints")) {
    MotionSource m{ReadJoints(gt, "joints", true), ReadSmplParams(gt)};
    CheckFrames(m, frames, gt_path, "'joints'", gt_path);
    c.rows.push_back({kRowNoisyInput, m});
  } else {
    has_noisy = false;
  }
  // The noisy row is scored only where the observation has data; so that a method is
  // compared with it on the same entries, each prediction is scored there too.
  if (has_noisy) {
    const torch::Tensor observed = FinitePoints(c.rows.back().second.joints);
    if (!observed.all().item<bool>()) {
      for (const auto& [label, m] : pred_rows) {
        const torch::Tensor joints =
            torch::where(observed.unsqueeze(-1), m.joints, torch::scalar_tensor(kNaN, torch::kFloat64));
        c.rows.push_back({label + kObservedEntriesSuffix, {joints, {}}});
      }
    }
  }
  return c;
}

std::vector<ReportRow> ScoreEvalCase(const EvalCase& c, const BodyProvider& body,
                                     const FootContactOptions& contact) {
  torch::Tensor gt_vertices;
  auto needs_vertices = [&](const MotionSource& m) { return m.params.defined() && c.gt.params.defined(); };
  if (std::any_of(c.rows.begin(), c.rows.end(), [&](const auto& r) { return needs_vertices(r.second); })) {
    PosedJoints(c.gt.params, body(), &gt_vertices);
  }
  const ScoredMotion gt{c.gt.joints, gt_vertices};
  std::vector<ReportRow> rows;
  rows.push_back({c.name, kRowGroundTruth, ScoreMotion(gt, gt, c.fps, contact, kNaN)});
  for (const auto& [label, m] : c.rows) {
    ScoredMotion pred{m.joints, {}};
    if (needs_vertices(m)) PosedJoints(m.params, body(), &pred.vertices);
    const bool timed = label != kRowNoisyInput;
    rows.push_back({c.name, label, ScoreMotion(pred, gt, c.fps, contact, timed ? c.runtime_s : kNaN)});
  }
  const auto find = [&](const char* label) -> const MotionSource* {
    for (const auto& [l, m] : c.rows) {
      if (l == label) return &m;
    }
    return nullptr;
  };
  const MotionSource* exported = find(kRowExportedMotion);
  const MotionSource* fused = find(kRowFusedJoints);
  if (exported && fused) {
    // Contacts from the fused joints do not matter: skating is blanked with the other
    // columns that describe one motion rather than the difference of two.
    MotionMetrics d = ScoreMotion({exported->joints, {}}, {fused->joints, {}}, c.fps, contact, kNaN);
    d.v2v_mm = d.accel_m_s2 = d.skate_m_s = kNaN;
    rows.push_back({c.name, kRowExportedVsFused, d});
  }
  return rows;
}

std::vector<EvalFiles> MatchEvalFiles(const std::string& gt_dir, const std::string& pred_dir,
                                      const std::string& noisy_dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(pred_dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".npz") {
      names.push_back(entry.path().filename().string());
    }
  }
  if (ec) throw Error(pred_dir, "cannot list the folder: " + ec.message());
  if (names.empty()) throw Error(pred_dir, "no .npz predictions in the folder");
  std::sort(names.begin(), names.end());
  std::vector<EvalFiles> out;
  for (const std::string& name : names) {
    EvalFiles f{name, (fs::path(gt_dir) / name).string(), (fs::path(pred_dir) / name).string(), ""};
    if (!fs::is_regular_file(f.gt)) {
      throw Error(gt_dir, "no ground truth '" + name + "' for " + f.pred + " (files are matched by name)");
    }
    if (!noisy_dir.empty()) {
      f.noisy = (fs::path(noisy_dir) / name).string();
      if (!fs::is_regular_file(f.noisy)) throw Error(noisy_dir, "no noisy input '" + name + "' for " + f.pred);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace mdvae
