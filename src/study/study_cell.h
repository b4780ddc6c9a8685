// One cell of a study: one method on one noisy clip, its scores and its cost, as one CSV row.
// Each cell is cached as its own small file (header + row, written atomically) so that a
// study killed midway resumes where it stopped; the study's CSV is those rows in order.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "eval/motion_metrics.h"

namespace mdvae {

struct StudyCell {
  std::string protocol, clip, method;
  std::string params;  // the tuned baseline setting ("" for the other methods)
  int64_t frames = 0;
  int64_t threads = 0;          // LibTorch intra-op threads the cell ran with
  double wall_ms_per_frame = NAN, cpu_ms_per_frame = NAN;  // NaN for the noisy input
  // Every entry of the clip (evaluate's row of the method).
  double mpjpe_mm = NAN, pa_mpjpe_mm = NAN, v2v_mm = NAN;
  double accel_err_m_s2 = NAN, accel_err_mm_frame2 = NAN, accel_m_s2 = NAN, skate_m_s = NAN;
  double gt_accel_m_s2 = NAN, gt_skate_m_s = NAN;  // the ground truth's own Accel and skating
  // Only the entries the noisy input observed (evaluate's "(observed entries)" twin; the same
  // as above when the input misses none).
  double obs_mpjpe_mm = NAN, obs_pa_mpjpe_mm = NAN, obs_accel_err_m_s2 = NAN, obs_accel_err_mm_frame2 = NAN,
         obs_accel_m_s2 = NAN, obs_skate_m_s = NAN;
};

// The numeric columns after the text ones (protocol, clip, method, params, frames, threads):
// name and field, in CSV order.
struct StudyColumn {
  const char* name;
  double StudyCell::*field;
};
const std::vector<StudyColumn>& StudyNumericColumns();

// Fills the metric fields from evaluate's rows: `all` (the method's row), `observed` (its
// "(observed entries)" twin, or `all` again) and `gt` (the "ground truth" row).
void SetCellMetrics(const MotionMetrics& all, const MotionMetrics& observed, const MotionMetrics& gt,
                    StudyCell* cell);

// v with `digits` significant digits, `missing` for NaN and infinities: the CSV rows below keep
// 10 and "", the reports (study_report.h) 3 and "n/a".
std::string StudySignificant(double v, int digits, const char* missing);

// "protocol,clip,method,params,frames,threads,wall_ms_per_frame,..." (no newline).
std::string StudyCsvHeader();
// One row (no newline); NaN as an empty field; numbers with 10 significant digits.
std::string StudyCsvRow(const StudyCell& cell);
// Parses a row written by StudyCsvRow; throws mdvae::Error("<where>: ...") for a wrong field count or a bad number.
StudyCell ParseStudyCsvRow(const std::string& line, const std::string& where);

// The cache file of a cell: header line + row line. Write is atomic; Read throws
// mdvae::Error("<path>: ...") for a missing, truncated or foreign file.
void WriteStudyCellFile(const std::string& path, const StudyCell& cell);
StudyCell ReadStudyCellFile(const std::string& path);

}  // namespace mdvae
