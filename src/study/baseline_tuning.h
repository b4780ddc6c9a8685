// Tuning a baseline on the validation split: every setting of its grid (study/baselines.h)
// runs on every validation clip, and the setting with the lowest mean MPJPE over the clips
// (all entries, as `evaluate` computes it) wins; ties go to the earlier grid entry. The test
// split is never looked at. The table of every setting's score is kept (the study writes it).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "study/baselines.h"

namespace mdvae {

struct TuningClip {
  torch::Tensor joints, mask, gt_joints;  // the observation's joints [N,22,3], mask [N,22], ground truth
  double fps = 30.0;
};

struct TuningRow {
  std::string protocol, method, params;
  double val_mpjpe_mm = NAN;  // mean over the clips where it is defined
  int64_t clips = 0;
  bool chosen = false;
};

// Scores the grid over `clips` and returns one row per setting (the winner marked) and, in
// *best, the winning setting. Throws mdvae::Error when there is no clip or no setting scores.
std::vector<TuningRow> TuneBaseline(BaselineKind kind, const std::string& protocol,
                                    const std::vector<TuningClip>& clips, BaselineParams* best);

// The winner among cached rows, matched back to the grid by its parameter string; throws
// mdvae::Error("<where>: ...") when no row is chosen or its setting is not in the grid.
BaselineParams ChosenParams(BaselineKind kind, double fps, const std::vector<TuningRow>& rows,
                            const std::string& where);

// CSV "protocol,method,params,val_mpjpe_mm,clips,chosen" with a header line, and back.
std::string FormatTuningCsv(const std::vector<TuningRow>& rows);
std::vector<TuningRow> ParseTuningCsv(const std::string& text, const std::string& where);

}  // namespace mdvae
