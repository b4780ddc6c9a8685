#include "study/study_cell.h"

#include <cstdlib>
#include <sstream>

#include "common/atomic_file.h"
#include "common/csv_line.h"
#include "common/error.h"

namespace mdvae {
namespace {

double ParseNumber(const std::string& text, const std::string& where, const char* column) {
  if (text.empty()) return NAN;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) throw MakeError(where, "column ", column, ": not a number '", text, "'");
  return v;
}

constexpr size_t kTextColumns = 6;  // protocol, clip, method, params, frames, threads

}  // namespace

std::string StudySignificant(double v, int digits, const char* missing) {
  if (!std::isfinite(v)) return missing;
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

const std::vector<StudyColumn>& StudyNumericColumns() {
  static const std::vector<StudyColumn> columns = {
      {"wall_ms_per_frame", &StudyCell::wall_ms_per_frame},
      {"cpu_ms_per_frame", &StudyCell::cpu_ms_per_frame},
      {"mpjpe_mm", &StudyCell::mpjpe_mm},
      {"pa_mpjpe_mm", &StudyCell::pa_mpjpe_mm},
      {"v2v_mm", &StudyCell::v2v_mm},
      {"accel_err_m_s2", &StudyCell::accel_err_m_s2},
      {"accel_err_mm_frame2", &StudyCell::accel_err_mm_frame2},
      {"accel_m_s2", &StudyCell::accel_m_s2},
      {"gt_accel_m_s2", &StudyCell::gt_accel_m_s2},
      {"skate_m_s", &StudyCell::skate_m_s},
      {"gt_skate_m_s", &StudyCell::gt_skate_m_s},
      {"obs_mpjpe_mm", &StudyCell::obs_mpjpe_mm},
      {"obs_pa_mpjpe_mm", &StudyCell::obs_pa_mpjpe_mm},
      {"obs_accel_err_m_s2", &StudyCell::obs_accel_err_m_s2},
      {"obs_accel_err_mm_frame2", &StudyCell::obs_accel_err_mm_frame2},
      {"obs_accel_m_s2", &StudyCell::obs_accel_m_s2},
      {"obs_skate_m_s", &StudyCell::obs_skate_m_s},
  };
  return columns;
}

void SetCellMetrics(const MotionMetrics& all, const MotionMetrics& observed, const MotionMetrics& gt,
                    StudyCell* c) {
  c->frames = all.frames;
  c->wall_ms_per_frame = all.runtime_ms_per_frame;
  c->mpjpe_mm = all.mpjpe_mm;
  c->pa_mpjpe_mm = all.pa_mpjpe_mm;
  c->v2v_mm = all.v2v_mm;
  c->accel_err_m_s2 = all.accel_error_m_s2;
  c->accel_err_mm_frame2 = all.accel_error_mm_frame2;
  c->accel_m_s2 = all.accel_m_s2;
  c->skate_m_s = all.skate_m_s;
  c->gt_accel_m_s2 = gt.accel_m_s2;
  c->gt_skate_m_s = gt.skate_m_s;
  c->obs_mpjpe_mm = observed.mpjpe_mm;
  c->obs_pa_mpjpe_mm = observed.pa_mpjpe_mm;
  c->obs_accel_err_m_s2 = observed.accel_error_m_s2;
  c->obs_accel_err_mm_frame2 = observed.accel_error_mm_frame2;
  c->obs_accel_m_s2 = observed.accel_m_s2;
  c->obs_skate_m_s = observed.skate_m_s;
}

std::string StudyCsvHeader() {
  std::string h = "protocol,clip,method,params,frames,threads";
  for (const StudyColumn& c : StudyNumericColumns()) h += std::string(",") + c.name;
  return h;
}

std::string StudyCsvRow(const StudyCell& cell) {
  std::string r = cell.protocol + "," + cell.clip + "," + cell.method + "," + cell.params + "," +
                  std::to_string(cell.frames) + "," + std::to_string(cell.threads);
  for (const StudyColumn& c : StudyNumericColumns()) r += "," + StudySignificant(cell.*(c.field), 10, "");
  return r;
}

StudyCell ParseStudyCsvRow(const std::string& line, const std::string& where) {
  const std::vector<std::string> f = SplitCsvLine(line);
  const size_t want = kTextColumns + StudyNumericColumns().size();
  if (f.size() != want) throw MakeError(where, "expected ", want, " fields, got ", f.size());
  StudyCell c;
  c.protocol = f[0], c.clip = f[1], c.method = f[2], c.params = f[3];
  c.frames = static_cast<int64_t>(ParseNumber(f[4], where, "frames"));
  c.threads = static_cast<int64_t>(ParseNumber(f[5], where, "threads"));
  for (size_t k = 0; k < StudyNumericColumns().size(); ++k) {
    const StudyColumn& col = StudyNumericColumns()[k];
    c.*(col.field) = ParseNumber(f[kTextColumns + k], where, col.name);
  }
  return c;
}

void WriteStudyCellFile(const std::string& path, const StudyCell& cell) {
  WriteFileAtomically(path, StudyCsvHeader() + "\n" + StudyCsvRow(cell) + "\n");
}

StudyCell ReadStudyCellFile(const std::string& path) {
  const std::string text = ReadFileToString(path);
  const size_t nl = text.find('\n');
  if (nl == std::string::npos || text.substr(0, nl) != StudyCsvHeader()) {
    throw Error(path, "not a study cell file (header differs; delete it to recompute the cell)");
  }
  std::string row = text.substr(nl + 1);
  if (row.empty() || row.back() != '\n') throw Error(path, "truncated study cell file (delete it to recompute)");
  row.pop_back();
  return ParseStudyCsvRow(row, path);
}

}  // namespace mdvae
