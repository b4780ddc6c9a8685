#include "study/study_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/atomic_file.h"
#include "study/pareto.h"
#include "study/svg_plot.h"

namespace mdvae {
namespace {

std::vector<std::string> Protocols(const std::vector<StudyMean>& means) {
  std::vector<std::string> out;
  for (const StudyMean& m : means) {
    if (std::find(out.begin(), out.end(), m.protocol) == out.end()) out.push_back(m.protocol);
  }
  return out;
}

std::string Group(const std::string& method) {
  if (method == "noisy") return "noisy input";
  if (method == "regression" || method.rfind("optimize:", 0) == 0 || method.rfind("finetune-clip:", 0) == 0) {
    return "denoiser";
  }
  return "baseline";
}

std::vector<size_t> OfProtocol(const std::vector<StudyMean>& means, const std::string& protocol) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < means.size(); ++i) {
    if (means[i].protocol == protocol) idx.push_back(i);
  }
  return idx;
}

}  // namespace

std::string StudyFixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

std::string StudyMillis(double v) { return StudySignificant(v, 3, "n/a"); }

std::vector<StudyMean> MeanCells(const std::vector<StudyCell>& cells) {
  std::vector<StudyMean> means;
  std::map<std::pair<std::string, std::string>, size_t> index;
  std::vector<std::vector<int64_t>> counts;
  for (const StudyCell& c : cells) {
    const auto key = std::make_pair(c.protocol, c.method);
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, means.size()).first;
      StudyMean m;
      m.protocol = c.protocol, m.method = c.method, m.params = c.params;
      m.mean.protocol = c.protocol, m.mean.method = c.method, m.mean.params = c.params, m.mean.clip = "mean";
      m.mean.threads = c.threads;
      for (const StudyColumn& col : StudyNumericColumns()) m.mean.*(col.field) = 0.0;
      means.push_back(m);
      counts.emplace_back(StudyNumericColumns().size(), 0);
    }
    StudyMean& m = means[it->second];
    ++m.clips;
    m.mean.frames += c.frames;
    for (size_t k = 0; k < StudyNumericColumns().size(); ++k) {
      const double v = c.*(StudyNumericColumns()[k].field);
      if (!std::isfinite(v)) continue;
      m.mean.*(StudyNumericColumns()[k].field) += v;
      ++counts[it->second][k];
    }
  }
  for (size_t i = 0; i < means.size(); ++i) {
    for (size_t k = 0; k < StudyNumericColumns().size(); ++k) {
      double& v = means[i].mean.*(StudyNumericColumns()[k].field);
      v = counts[i][k] > 0 ? v / static_cast<double>(counts[i][k]) : NAN;
    }
  }
  return means;
}

std::string FormatStudyCsv(const std::vector<StudyCell>& cells) {
  std::string out = StudyCsvHeader() + "\n";
  for (const StudyCell& c : cells) out += StudyCsvRow(c) + "\n";
  return out;
}

std::vector<size_t> RuntimeParetoFront(const std::vector<StudyMean>& means, const std::string& protocol) {
  const std::vector<size_t> idx = OfProtocol(means, protocol);
  std::vector<ParetoPoint> points;
  for (size_t i : idx) points.push_back({means[i].mean.wall_ms_per_frame, means[i].mean.mpjpe_mm});
  std::vector<size_t> front;
  for (size_t k : ParetoFront(points)) front.push_back(idx[k]);
  return front;
}

std::string FormatStudySummary(const std::vector<StudyMean>& means, const std::vector<TuningRow>& tuning,
                               const std::string& heading) {
  std::ostringstream s;
  s << heading;
  for (const std::string& p : Protocols(means)) {
    const std::vector<size_t> front = RuntimeParetoFront(means, p);
    s << "\n## " << p << "\n\n"
      << "| method | params | clips | MPJPE (mm) | MPJPE observed (mm) | PA-MPJPE (mm) | V2V (mm) | accel err (m/s^2) "
         "| Accel (m/s^2) | GT Accel (m/s^2) | skate (m/s) | wall (ms/frame) | CPU (ms/frame) | Pareto |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (size_t i : OfProtocol(means, p)) {
      const StudyMean& m = means[i];
      const StudyCell& c = m.mean;
      const bool on_front = std::find(front.begin(), front.end(), i) != front.end();
      s << "| " << m.method << " | " << (m.params.empty() ? "" : m.params) << " | " << m.clips << " | "
        << StudyFixed(c.mpjpe_mm, 1) << " | " << StudyFixed(c.obs_mpjpe_mm, 1) << " | " << StudyFixed(c.pa_mpjpe_mm, 1) << " | "
        << StudyFixed(c.v2v_mm, 1) << " | " << StudyFixed(c.accel_err_m_s2, 2) << " | " << StudyFixed(c.accel_m_s2, 2) << " | "
        << StudyFixed(c.gt_accel_m_s2, 2) << " | " << StudyFixed(c.skate_m_s, 3) << " | " << StudyMillis(c.wall_ms_per_frame)
        << " | " << StudyMillis(c.cpu_ms_per_frame) << " | " << (on_front ? "yes" : "") << " |\n";
    }
  }
  if (!tuning.empty()) {
    s << "\n## Baselines tuned on the validation split\n\n"
      << "Lowest mean validation MPJPE wins (in bold); the test split is never used to choose.\n\n"
      << "| protocol | method | params | val MPJPE (mm) | val clips |\n|---|---|---|---|---|\n";
    for (const TuningRow& r : tuning) {
      const std::string b = r.chosen ? "**" : "";
      s << "| " << r.protocol << " | " << r.method << " | " << b << r.params << b << " | " << b
        << StudyFixed(r.val_mpjpe_mm, 2) << b << " | " << r.clips << " |\n";
    }
  }
  return s.str();
}

std::string MpjpeVsRuntimeSvg(const std::vector<StudyMean>& means, const std::string& protocol) {
  std::vector<PlotPoint> points;
  std::vector<size_t> idx = OfProtocol(means, protocol), front;
  const std::vector<size_t> f = RuntimeParetoFront(means, protocol);
  for (size_t k = 0; k < idx.size(); ++k) {
    const StudyMean& m = means[idx[k]];
    points.push_back({m.mean.wall_ms_per_frame, m.mean.mpjpe_mm, m.method, Group(m.method)});
  }
  for (size_t i : f) front.push_back(static_cast<size_t>(std::find(idx.begin(), idx.end(), i) - idx.begin()));
  PlotOptions o;
  o.title = protocol + ": MPJPE against run time (means over clips)";
  o.x_label = "wall time (ms per frame)";
  o.y_label = "MPJPE (mm)";
  o.log_x = true;
  return ScatterPlotSvg(points, o, front);
}

std::string AccelVsMpjpeSvg(const std::vector<StudyMean>& means, const std::string& protocol) {
  std::vector<PlotPoint> points;
  for (size_t i : OfProtocol(means, protocol)) {
    const StudyMean& m = means[i];
    points.push_back({m.mean.mpjpe_mm, m.mean.accel_err_m_s2, m.method, Group(m.method)});
  }
  PlotOptions o;
  o.title = protocol + ": acceleration error against MPJPE (means over clips)";
  o.x_label = "MPJPE (mm)";
  o.y_label = "acceleration error (m/s^2)";
  return ScatterPlotSvg(points, o);
}

std::vector<std::string> WriteStudyReports(const std::string& dir, const std::vector<StudyCell>& cells,
                                           const std::vector<TuningRow>& tuning, const std::string& heading) {
  namespace fs = std::filesystem;
  const std::vector<StudyMean> means = MeanCells(cells);
  std::vector<std::pair<std::string, std::string>> files = {
      {"study.csv", FormatStudyCsv(cells)},
      {"summary.md", FormatStudySummary(means, tuning, heading)},
      {"tuning.csv", FormatTuningCsv(tuning)},
  };
  for (const std::string& p : Protocols(means)) {
    files.emplace_back(p + "_mpjpe_vs_runtime.svg", SvgDocument(MpjpeVsRuntimeSvg(means, p)));
    files.emplace_back(p + "_accel_vs_mpjpe.svg", SvgDocument(AccelVsMpjpeSvg(means, p)));
  }
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    const std::string path = (fs::path(dir) / name).string();
    WriteFileAtomically(path, text);
    written.push_back(path);
  }
  return written;
}

}  // namespace mdvae
