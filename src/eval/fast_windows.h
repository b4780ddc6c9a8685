// The fastest windows of an evaluation: does a method keep fast motion, or smooth it away?
// Every case is cut into whole, non-overlapping windows; the windows are ranked by the ground
// truth's mean joint speed over the whole evaluation (all files together), and the fastest
// fraction is scored on its own. A method that flattens runs and jumps shows it there: its
// Accel (mean acceleration magnitude) falls below the ground truth's on those windows, while
// over a whole split slow frames hide it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "eval/eval_case.h"

namespace mdvae {

struct FastWindowOptions {
  double fraction = 0.1;  // of all windows, in (0, 1]
  int64_t frames = 30;    // window length (1 s at 30 Hz); at least 3 for an acceleration
  // Throws "<where>: ..." for a fraction outside (0, 1] or frames < 3.
  void Validate(const std::string& where) const;
};

// One window of one case: frames [start, start + frames).
struct EvalWindow {
  size_t case_index = 0;
  int64_t start = 0;
  double gt_speed_m_s = 0.0;  // mean over frame steps and joints of |x_t - x_{t-1}| * fps
};

// The whole windows of `c` (a remainder shorter than `frames` is left out), case_index as
// given. Steps with a missing joint on either side are skipped; a window with none left has
// speed 0 (it cannot be among the fastest for a reason of its own).
std::vector<EvalWindow> CaseWindows(const EvalCase& c, size_t case_index, int64_t frames);

// The fastest ceil(fraction * windows.size()) windows, fastest first (ties by case, then
// start, so the choice does not depend on the order the cases were scored in).
std::vector<EvalWindow> FastestWindows(std::vector<EvalWindow> windows, double fraction);

// `c` cut to frames [start, start + frames): the ground truth's and every row's joints and
// parameters; the runtime is dropped (a window did not time itself). Throws when the range
// is outside the case.
EvalCase SliceEvalCase(const EvalCase& c, int64_t start, int64_t frames);

// Label of a row restricted to the fastest windows: "<label> (fastest 10% windows)".
std::string FastWindowLabel(const std::string& label, double fraction);

// ScoreEvalCase on each of `windows` (all of one case `c`), the labels made FastWindowLabel and
// the file named "<name>@<start>" (the first frame of the window).
std::vector<ReportRow> ScoreFastWindows(const EvalCase& c, const std::vector<EvalWindow>& windows,
                                        const FastWindowOptions& options, const BodyProvider& body,
                                        const FootContactOptions& contact);

}  // namespace mdvae
