// The evaluation report: per-file rows, mean rows per label (folder mode), and
// the markdown table / CSV `mdvae evaluate` prints and writes.
#pragma once

#include <string>
#include <vector>

#include "eval/eval_case.h"

namespace mdvae {

// One "mean" row per label (first-seen order): the mean over files of each metric,
// skipping files where it is n/a; frames is the total.
std::vector<ReportRow> MeanRows(const std::vector<ReportRow>& rows);

// | file | row | frames | MPJPE (mm) | PA-MPJPE (mm) | V2V (mm) | accel err (m/s^2) |
// accel err (mm/frame^2) | Accel (m/s^2) | skate (m/s) | runtime (ms/frame) |, n/a for NaN.
std::string FormatMarkdownReport(const std::vector<ReportRow>& rows);
// Header file,row,frames,mpjpe_mm,pa_mpjpe_mm,v2v_mm,accel_err_m_s2,accel_err_mm_frame2,
// accel_m_s2,skate_m_s,runtime_ms_per_frame; empty fields for n/a.
std::string FormatCsvReport(const std::vector<ReportRow>& rows);

// `base` without a trailing .csv or .md: the stem both report files share.
std::string ReportBasePath(const std::string& base);

// Writes <base>.csv and <base>.md (a trailing .csv/.md on `base` is dropped), both
// through temporary files renamed only once both are complete.
void WriteReportFiles(const std::string& base, const std::vector<ReportRow>& rows);

}  // namespace mdvae
