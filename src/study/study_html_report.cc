#include "study/study_html_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "eval/noise_protocols.h"
#include "study/study_clips.h"
#include "study/study_report.h"
#include "study/svg_plot.h"
#include "view/clip_from_files.h"

namespace mdvae {
namespace {

namespace fs = std::filesystem;

// The markdown heading as HTML: "# ..." lines dropped (the page has its title), `code` kept.
std::string HeadingHtml(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::string p;
    bool code = false;
    for (char c : XmlEscape(line)) {
      if (c == '`') {
        p += code ? "</code>" : "<code>";
        code = !code;
      } else {
        p += c;
      }
    }
    if (code) p += "</code>";
    out += "<p>" + p + "</p>\n";
  }
  return out;
}

std::string Cells(const std::vector<std::string>& values, const char* tag) {
  std::string row = "<tr>";
  for (const std::string& v : values) row += std::string("<") + tag + ">" + v + "</" + tag + ">";
  return row + "</tr>\n";
}

// The tables' and plots' style: a few lines, the page's size is the viewer's data.
constexpr char kStyle[] =
    "<style>\n"
    ".mdvae-study-table { border-collapse: collapse; margin: 6px 0 12px; font-variant-numeric: tabular-nums; }\n"
    ".mdvae-study-table th, .mdvae-study-table td { border: 1px solid #ced4da; padding: 3px 8px; text-align: right; }\n"
    ".mdvae-study-table td { white-space: nowrap; }\n"
    ".mdvae-study-table th { background: #e9ecef; }\n"
    ".mdvae-study-table td:first-child, .mdvae-study-table td:nth-child(2) { text-align: left; }\n"
    ".mdvae-study-table tr.mdvae-pareto td:first-child { font-weight: bold; }\n"
    ".mdvae-study-plots { display: flex; flex-wrap: wrap; gap: 12px; }\n"
    // Two plots side by side on a laptop screen (the SVGs have a viewBox: they scale).
    ".mdvae-study-plots svg { background: #fff; width: 600px; max-width: 100%; height: auto; }\n"
    ".mdvae-study-tuning summary { cursor: pointer; font-weight: bold; font-size: 1.17em; margin: 12px 0 6px; }\n"
    "</style>\n";

// A page without the viewer (--study_view_clips 0): the viewer page needs a clip.
std::string PlainPage(const std::string& title, const std::vector<std::string>& sections) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                     XmlEscape(title) +
                     "</title>\n<style>body { font: 14px/1.4 system-ui, sans-serif; margin: 16px 24px; color: #212529; "
                     "background: #f8f9fa; }</style>\n</head>\n<body>\n<h1>" +
                     XmlEscape(title) + "</h1>\n";
  for (const std::string& s : sections) html += "<section class=\"mdvae-section\">\n" + s + "\n</section>\n";
  return html + "</body>\n</html>\n";
}

void CutFrames(ViewerClip* clip, int64_t max_frames) {
  if (max_frames <= 0) return;
  for (ViewerSequence& s : clip->sequences) {
    if (s.num_frames <= max_frames) continue;
    s.num_frames = max_frames;
    s.joints.resize(static_cast<size_t>(max_frames) * 22 * 3);
    if (!s.noise_variance.empty()) s.noise_variance.resize(static_cast<size_t>(max_frames) * 22);
  }
}

}  // namespace

std::string StudyPredictionPath(const std::string& study_dir, const std::string& protocol, const std::string& method,
                                const std::string& take) {
  return (fs::path(study_dir) / "predictions" / protocol / method / (take + ".npz")).string();
}

std::vector<std::pair<std::string, std::string>> ChooseStudyViewClips(const std::vector<StudyCell>& cells, int64_t n) {
  std::vector<std::string> protocols;
  std::vector<std::vector<std::string>> takes;
  for (const StudyCell& c : cells) {
    auto p = std::find(protocols.begin(), protocols.end(), c.protocol);
    if (p == protocols.end()) {
      protocols.push_back(c.protocol);
      takes.emplace_back();
      p = protocols.end() - 1;
    }
    std::vector<std::string>& t = takes[static_cast<size_t>(p - protocols.begin())];
    if (std::find(t.begin(), t.end(), c.clip) == t.end()) t.push_back(c.clip);
  }
  std::vector<std::pair<std::string, std::string>> out;
  if (n <= 0) return out;
  for (size_t k = 0; k < protocols.size(); ++k) {
    const int64_t m = static_cast<int64_t>(takes[k].size());
    const int64_t count = std::min(n, m);
    for (int64_t i = 0; i < count; ++i) out.emplace_back(protocols[k], takes[k][static_cast<size_t>(i * m / count)]);
  }
  return out;
}

ViewerClip StudyViewClip(const std::string& study_dir, const std::string& split, const std::string& protocol,
                         const std::string& take, const std::vector<std::string>& methods, int64_t max_frames,
                         std::ostream& log) {
  std::vector<std::string> paths = {StudyClipPath(study_dir, split, ParseNoiseProtocol(protocol), take)};
  ClipFromFilesOptions o;
  o.labels = {"noisy input"};
  for (const std::string& m : methods) {
    if (m == "noisy") continue;
    const std::string pred = StudyPredictionPath(study_dir, protocol, m, take);
    if (!fs::exists(pred)) {
      log << "study: " << pred << ": no prediction to show in report.html (left out)\n";
      continue;
    }
    paths.push_back(pred);
    o.labels.push_back(m);
  }
  o.name = protocol + " / " + take;
  ViewerClip clip = ViewerClipFromFiles(paths, o);
  CutFrames(&clip, max_frames);
  return clip;
}

std::vector<std::string> StudyHtmlSections(const std::vector<StudyMean>& means, const std::vector<TuningRow>& tuning,
                                           const std::string& heading) {
  std::vector<std::string> sections = {kStyle + HeadingHtml(heading)};
  std::vector<std::string> protocols;
  for (const StudyMean& m : means) {
    if (std::find(protocols.begin(), protocols.end(), m.protocol) == protocols.end()) protocols.push_back(m.protocol);
  }
  for (const std::string& p : protocols) {
    const std::vector<size_t> front = RuntimeParetoFront(means, p);
    std::string s =
        "<h2>" + XmlEscape(p) + "</h2>\n<table class=\"mdvae-study-table\" data-protocol=\"" + XmlEscape(p) + "\">\n";
    s += Cells({"method", "params", "clips", "MPJPE (mm)", "MPJPE observed (mm)", "PA-MPJPE (mm)", "V2V (mm)",
                "accel err (m/s<sup>2</sup>)", "Accel (m/s<sup>2</sup>)", "GT Accel (m/s<sup>2</sup>)", "skate (m/s)",
                "wall (ms/frame)", "CPU (ms/frame)", "Pareto"},
               "th");
    for (size_t i = 0; i < means.size(); ++i) {
      const StudyMean& m = means[i];
      if (m.protocol != p) continue;
      const StudyCell& c = m.mean;
      const bool on_front = std::find(front.begin(), front.end(), i) != front.end();
      std::string row = Cells({XmlEscape(m.method), XmlEscape(m.params), std::to_string(m.clips),
                               StudyFixed(c.mpjpe_mm, 1), StudyFixed(c.obs_mpjpe_mm, 1), StudyFixed(c.pa_mpjpe_mm, 1),
                               StudyFixed(c.v2v_mm, 1), StudyFixed(c.accel_err_m_s2, 2), StudyFixed(c.accel_m_s2, 2),
                               StudyFixed(c.gt_accel_m_s2, 2), StudyFixed(c.skate_m_s, 3),
                               StudyMillis(c.wall_ms_per_frame), StudyMillis(c.cpu_ms_per_frame), on_front ? "yes" : ""},
                              "td");
      if (on_front) row.replace(0, 4, "<tr class=\"mdvae-pareto\">");
      s += row;
    }
    s += "</table>\n<div class=\"mdvae-study-plots\">\n" + MpjpeVsRuntimeSvg(means, p) + "\n" +
         AccelVsMpjpeSvg(means, p) + "\n</div>";
    sections.push_back(s);
  }
  if (!tuning.empty()) {
    // Folded: every grid setting of every baseline is a hundred rows, which would push the viewer
    // far below the means tables.
    std::string s = "<details class=\"mdvae-study-tuning\"><summary>Baselines tuned on the validation split (" +
                    std::to_string(tuning.size()) +
                    " settings)</summary>\n<p>Lowest mean validation MPJPE wins (in bold); the scored split is never "
                    "used to choose.</p>\n<table class=\"mdvae-study-table mdvae-tuning-table\">\n";
    s += Cells({"protocol", "method", "params", "val MPJPE (mm)", "val clips"}, "th");
    for (const TuningRow& r : tuning) {
      const std::string b = r.chosen ? "<b>" : "", e = r.chosen ? "</b>" : "";
      s += Cells({XmlEscape(r.protocol), XmlEscape(r.method), b + XmlEscape(r.params) + e,
                  b + StudyFixed(r.val_mpjpe_mm, 2) + e, std::to_string(r.clips)},
                 "td");
    }
    sections.push_back(s + "</table>\n</details>");
  }
  return sections;
}

std::string WriteStudyHtmlReport(const std::string& study_dir, const std::string& split,
                                 const std::vector<StudyCell>& cells, const std::vector<TuningRow>& tuning,
                                 const std::string& heading, const StudyHtmlReportOptions& options, std::ostream& log) {
  ViewerPage page;
  page.title = "Study: " + fs::path(study_dir).lexically_normal().filename().string();
  page.extra_html_sections = StudyHtmlSections(MeanCells(cells), tuning, heading);
  for (const auto& [protocol, take] : ChooseStudyViewClips(cells, options.view_clips)) {
    std::vector<std::string> methods;  // the clip's scored methods, in the study's order
    for (const StudyCell& c : cells) {
      if (c.protocol == protocol && c.clip == take) methods.push_back(c.method);
    }
    try {
      page.clips.push_back(StudyViewClip(study_dir, split, protocol, take, methods, options.view_max_frames, log));
    } catch (const std::exception& e) {
      const std::string what = e.what();
      log << "study: report.html: " << protocol << " " << take << ": " << what.substr(0, what.find('\n'))
          << " (left out)\n";
    }
  }
  const std::string path = (fs::path(study_dir) / "report.html").string();
  if (!page.clips.empty()) {
    try {
      WriteViewerPage(page, ViewerPageOptions{}, path);
      return path;
    } catch (const Error& e) {  // a clip the viewer refuses costs the viewer, not the tables
      log << "study: report.html: " << e.what() << " (written without the viewer)\n";
    }
  }
  WriteFileAtomically(path, PlainPage(page.title, page.extra_html_sections));
  return path;
}

}  // namespace mdvae
