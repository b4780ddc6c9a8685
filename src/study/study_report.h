// A study's outputs, each made by a function that returns its text so that other reports
// (e.g. an HTML page) can reuse the pieces: the CSV of every cell, the means per protocol
// and method, the markdown summary (means, Pareto front, tuned baseline settings), and two
// SVG plots per protocol (MPJPE against wall ms per frame with the Pareto front; acceleration
// error against MPJPE).
#pragma once

#include <string>
#include <vector>

#include "study/baseline_tuning.h"
#include "study/study_cell.h"

namespace mdvae {

// The mean of every numeric column over a protocol x method's clips (each column over the
// clips where it is defined, as evaluate's mean rows); frames is the total, threads the first.
struct StudyMean {
  std::string protocol, method, params;
  int64_t clips = 0;
  StudyCell mean;
};

// One per (protocol, method), in first-seen order.
std::vector<StudyMean> MeanCells(const std::vector<StudyCell>& cells);

// The summary's number formats, shared by every report so that they print the same values:
// `digits` after the point, and wall time per frame with 3 significant digits (enough for the
// fast baselines' 0.004 ms and the slow modes); "n/a" for NaN.
std::string StudyFixed(double v, int digits);
std::string StudyMillis(double v);

// StudyCsvHeader() then one StudyCsvRow per cell, newline-terminated.
std::string FormatStudyCsv(const std::vector<StudyCell>& cells);

// Indices into `means` of the protocol's methods on the Pareto front of (wall ms per frame,
// MPJPE), by increasing time; methods without a time (the noisy input) are left out.
std::vector<size_t> RuntimeParetoFront(const std::vector<StudyMean>& means, const std::string& protocol);

// Markdown: per protocol a table of the means (a "Pareto" column marks the front), then the
// tuning table (every setting's validation MPJPE, the chosen one in bold). `heading` is
// printed first (e.g. the study's settings).
std::string FormatStudySummary(const std::vector<StudyMean>& means, const std::vector<TuningRow>& tuning,
                               const std::string& heading);

// The <svg> elements of one protocol's plots (study/svg_plot.h; SvgDocument for a file).
std::string MpjpeVsRuntimeSvg(const std::vector<StudyMean>& means, const std::string& protocol);
std::string AccelVsMpjpeSvg(const std::vector<StudyMean>& means, const std::string& protocol);

// Writes DIR/study.csv, DIR/summary.md, DIR/tuning.csv and, per protocol,
// DIR/<protocol>_mpjpe_vs_runtime.svg and DIR/<protocol>_accel_vs_mpjpe.svg, each atomically.
// Returns the paths written.
std::vector<std::string> WriteStudyReports(const std::string& dir, const std::vector<StudyCell>& cells,
                                           const std::vector<TuningRow>& tuning, const std::string& heading);

}  // namespace mdvae
