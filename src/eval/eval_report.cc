#include "eval/eval_report.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "common/atomic_file.h"

namespace mdvae {
namespace {

std::vector<double> Values(const MotionMetrics& m) {
  return {m.mpjpe_mm,   m.pa_mpjpe_mm,           m.v2v_mm,
          m.accel_error_m_s2, m.accel_error_mm_frame2, m.accel_m_s2,
          m.skate_m_s,  m.runtime_ms_per_frame};
}

MotionMetrics FromValues(int64_t frames, const std::vector<double>& v) {
  MotionMetrics m;
  m.frames = frames;
  m.mpjpe_mm = v[0], m.pa_mpjpe_mm = v[1], m.v2v_mm = v[2];
  m.accel_error_m_s2 = v[3], m.accel_error_mm_frame2 = v[4], m.accel_m_s2 = v[5];
  m.skate_m_s = v[6], m.runtime_ms_per_frame = v[7];
  return m;
}

std::string Number(double v, const char* format, const char* missing) {
  if (!std::isfinite(v)) return missing;
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

}  // namespace

std::vector<ReportRow> MeanRows(const std::vector<ReportRow>& rows) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const ReportRow*>> by_label;
  for (const ReportRow& r : rows) {
    if (!by_label.count(r.label)) order.push_back(r.label);
    by_label[r.label].push_back(&r);
  }
  std::vector<ReportRow> out;
  for (const std::string& label : order) {
    std::vector<double> sum(8, 0.0);
    std::vector<int> count(8, 0);
    int64_t frames = 0;
    for (const ReportRow* r : by_label[label]) {
      frames += r->metrics.frames;
      const std::vector<double> v = Values(r->metrics);
      for (size_t k = 0; k < v.size(); ++k) {
        if (std::isfinite(v[k])) sum[k] += v[k], ++count[k];
      }
    }
    for (size_t k = 0; k < sum.size(); ++k) sum[k] = count[k] ? sum[k] / count[k] : std::nan("");
    out.push_back({"mean", label, FromValues(frames, sum)});
  }
  return out;
}

std::string FormatMarkdownReport(const std::vector<ReportRow>& rows) {
  std::string s =
      "| file | row | frames | MPJPE (mm) | PA-MPJPE (mm) | V2V (mm) | accel err (m/s^2) | "
      "accel err (mm/frame^2) | Accel (m/s^2) | skate (m/s) | runtime (ms/frame) |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ReportRow& r : rows) {
    s += "| " + r.file + " | " + r.label + " | " + std::to_string(r.metrics.frames) + " |";
    const std::vector<double> v = Values(r.metrics);
    const char* formats[] = {"%.1f", "%.1f", "%.1f", "%.2f", "%.2f", "%.2f", "%.3f", "%.2f"};
    for (size_t k = 0; k < v.size(); ++k) s += " " + Number(v[k], formats[k], "n/a") + " |";
    s += "\n";
  }
  return s;
}

std::string FormatCsvReport(const std::vector<ReportRow>& rows) {
  std::string s =
      "file,row,frames,mpjpe_mm,pa_mpjpe_mm,v2v_mm,accel_err_m_s2,accel_err_mm_frame2,"
      "accel_m_s2,skate_m_s,runtime_ms_per_frame\n";
  for (const ReportRow& r : rows) {
    s += r.file + "," + r.label + "," + std::to_string(r.metrics.frames);
    for (double v : Values(r.metrics)) s += "," + Number(v, "%.6g", "");
    s += "\n";
  }
  return s;
}

std::string ReportBasePath(const std::string& base) {
  std::string out = base;
  for (const std::string ext : {".csv", ".md"}) {
    if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
      out.resize(out.size() - ext.size());
    }
  }
  return out;
}

void WriteReportFiles(const std::string& base_in, const std::vector<ReportRow>& rows) {
  const std::string base = ReportBasePath(base_in);
  AtomicFileWriter csv(base + ".csv"), md(base + ".md");
  csv.stream() << FormatCsvReport(rows);
  md.stream() << FormatMarkdownReport(rows);
  csv.Commit();
  md.Commit();
}

}  // namespace mdvae
