// What `mdvae evaluate` compares: a ground truth and the labelled motions scored
// against it, read from the file layouts the project writes (observations,
// denoise outputs, AMASS sequences, any npz with `joints`).
#pragma once

#include <torch/torch.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "eval/foot_skating.h"
#include "eval/motion_metrics.h"
#include "eval/smpl_params.h"

namespace mdvae {

class BodyModel;

// Row labels, in table order.
extern const char* const kRowGroundTruth;     // "ground truth" (reference Accel / skating)
extern const char* const kRowExportedMotion;  // "exported motion": the file's poses/trans (what users take away)
extern const char* const kRowFusedJoints;     // "fused joints"
extern const char* const kRowDecodedParams;   // "decoded params": M_beta of the decoder's rotations
// "decoded joints": the decoder's own joint positions (the state's joint slots), the decoded
// motion before any fusion; they and the rotations' forward kinematics disagree.
extern const char* const kRowDecodedJoints;
extern const char* const kRowNoisyInput;      // "noisy input"
// The exported motion's joints scored against the fused joints instead of the ground truth:
// how far what is written is from what is reported (MPJPE, PA-MPJPE and acceleration error
// only; V2V, Accel and skating n/a).
extern const char* const kRowExportedVsFused;  // "exported vs fused joints"
// Appended to a prediction's label for its row restricted to the entries the noisy
// input observed (added when the noisy input has missing entries).
extern const char* const kObservedEntriesSuffix;  // " (observed entries)"

struct MotionSource {
  torch::Tensor joints;  // [N,22,3] float64 metres, NaN where missing
  SmplParams params;     // defined when the motion has body parameters (V2V)
};

struct EvalCase {
  std::string name;   // the prediction file's name
  double fps = 0.0;
  MotionSource gt;
  std::vector<std::pair<std::string, MotionSource>> rows;
  double runtime_s;   // the prediction's 'runtime_s' / 'seconds', NaN when absent
};

// The body model, loaded only when a file needs it (AMASS input, decoded params, V2V).
using BodyProvider = std::function<const BodyModel&()>;

// Ground truth, by precedence: `gt_joints` (+ gt_poses/gt_trans/gt_betas) of an
// observation; an AMASS sequence (joints through the body model; resampled to the
// prediction's frame rate when that differs); `joints`. Prediction, in this row order:
// `poses`|`root_orient`+`pose_body` with `trans` -> "exported motion" (joints = M_beta of
// the parameters); `joints` -> "fused joints"; `decoded_poses` + `decoded_trans` (+
// `decoded_betas`, else the file's `betas`; denoise outputs) -> "decoded params";
// `decoded_joints` -> "decoded joints"; then the noisy input.
// Noisy input: `noisy_path`'s `joints` (mask applied), or the ground-truth file's own
// `joints` when it is an observation and `noisy_path` is empty. When the noisy input
// misses entries (mask 0 or NaN), every prediction row gets a twin "<label> (observed
// entries)" scored only where the noisy row is (joints only: no V2V).
// Throws one-line mdvae::Errors naming the file for missing keys and frame / joint
// mismatches.
EvalCase LoadEvalCase(const std::string& gt_path, const std::string& pred_path,
                      const std::string& noisy_path, const BodyProvider& body);

struct ReportRow {
  std::string file;
  std::string label;
  MotionMetrics metrics;
};

// One row per motion: ground truth, then the case's rows (vertices through the body
// when both sides have parameters), then "exported vs fused joints" when the case has both.
std::vector<ReportRow> ScoreEvalCase(const EvalCase& c, const BodyProvider& body,
                                     const FootContactOptions& contact);

// GT/PRED(/NOISY) triples for folder mode: every *.npz of `pred_dir` (sorted) with the
// same name in `gt_dir` (and `noisy_dir` when not empty). Throws
// "<gt_dir>: no ground truth 'x.npz' for <pred_dir>/x.npz" and for an empty pred_dir.
struct EvalFiles { std::string name, gt, pred, noisy; };
std::vector<EvalFiles> MatchEvalFiles(const std::string& gt_dir, const std::string& pred_dir,
                                      const std::string& noisy_dir);

}  // namespace mdvae
