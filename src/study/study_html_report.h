// A study's report as one self-contained HTML page (STUDY_DIR/report.html), built on the motion
// viewer's page (view/viewer_page.h) so that it opens offline from file://: the summary table of
// summary.md as HTML tables (per protocol the means of each method, its tuned baseline setting,
// the Pareto column; then the tuning table, folded), the SVG plots inlined, and a 3D viewer with a clip
// selector over a few chosen clips per protocol, each showing the ground truth, the noisy input
// and every method's output overlaid (denoise outputs with their predicted noise variance).
// The viewer reads the predictions the study scored (STUDY_DIR/predictions/...): the outputs
// shown are the ones the table's numbers come from, and the report costs no method run.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "study/baseline_tuning.h"
#include "study/study_cell.h"
#include "study/study_report.h"
#include "view/viewer_page.h"

namespace mdvae {

struct StudyHtmlReportOptions {
  // Clips shown in the viewer per protocol, spread evenly over the scored clips; 0: no viewer.
  int64_t view_clips = 2;
  // Each shown clip's first N frames only: the page grows by about 0.35 KB per sequence and
  // frame, so a long take with many methods would otherwise make a page of tens of MB.
  int64_t view_max_frames = 300;
};

// STUDY_DIR/predictions/<protocol>/<method>/<take>.npz: where a study writes a method's output.
std::string StudyPredictionPath(const std::string& study_dir, const std::string& protocol, const std::string& method,
                                const std::string& take);

// (protocol, take) of n clips per protocol spread evenly over the takes the cells scored (take
// floor(i M / n) of M, in cell order); all of them when n >= M.
std::vector<std::pair<std::string, std::string>> ChooseStudyViewClips(const std::vector<StudyCell>& cells, int64_t n);

// The viewer clip of one scored clip: its noisy clip (STUDY_DIR/clips/<split>/<protocol>/<take>.npz,
// labelled "noisy input", with its ground truth, the reference) and the prediction of each of
// `methods` (labelled with the method's name; "noisy" is the input itself and adds nothing),
// cut to max_frames. A method whose prediction file is missing is left out with one line on
// `log`. Throws mdvae::Error("<file>: ...") for an unreadable clip or prediction.
ViewerClip StudyViewClip(const std::string& study_dir, const std::string& split, const std::string& protocol,
                         const std::string& take, const std::vector<std::string>& methods, int64_t max_frames,
                         std::ostream& log);

// The HTML sections of the page: the heading (summary.md's, as a paragraph), per protocol the
// means table and the two plots, then the tuning table.
std::vector<std::string> StudyHtmlSections(const std::vector<StudyMean>& means, const std::vector<TuningRow>& tuning,
                                           const std::string& heading);

// Writes STUDY_DIR/report.html atomically (WriteViewerPage) and returns its path. A chosen clip
// that cannot be shown is one line on `log` and left out; with no clip left the page has the
// tables and plots only. Throws mdvae::Error when the page cannot be written.
std::string WriteStudyHtmlReport(const std::string& study_dir, const std::string& split,
                                 const std::vector<StudyCell>& cells, const std::vector<TuningRow>& tuning,
                                 const std::string& heading, const StudyHtmlReportOptions& options, std::ostream& log);

}  // namespace mdvae
