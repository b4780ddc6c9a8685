#include "study/baseline_tuning.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "common/csv_line.h"
#include "common/error.h"
#include "eval/position_error.h"

namespace mdvae {

std::vector<TuningRow> TuneBaseline(BaselineKind kind, const std::string& protocol,
                                    const std::vector<TuningClip>& clips, BaselineParams* best) {
  const std::string name = BaselineName(kind);
  if (clips.empty()) throw MakeError(name, "no validation clip to tune on (", protocol, ")");
  const std::vector<BaselineParams> grid = BaselineGrid(kind, clips.front().fps);
  std::vector<TuningRow> rows;
  int64_t winner = -1;
  for (size_t g = 0; g < grid.size(); ++g) {
    TuningRow row{protocol, name, BaselineParamString(grid[g]), NAN, 0, false};
    double sum = 0;
    for (const TuningClip& c : clips) {
      const double e = MpjpeMm(RunBaseline(grid[g], c.joints, c.mask, c.fps), c.gt_joints);
      if (!std::isfinite(e)) continue;
      sum += e;
      ++row.clips;
    }
    if (row.clips > 0) row.val_mpjpe_mm = sum / static_cast<double>(row.clips);
    if (std::isfinite(row.val_mpjpe_mm) && (winner < 0 || row.val_mpjpe_mm < rows[winner].val_mpjpe_mm)) {
      winner = static_cast<int64_t>(g);
    }
    rows.push_back(row);
  }
  if (winner < 0) throw MakeError(name, "no setting scored on the validation clips (", protocol, ")");
  rows[winner].chosen = true;
  *best = grid[winner];
  return rows;
}

BaselineParams ChosenParams(BaselineKind kind, double fps, const std::vector<TuningRow>& rows,
                            const std::string& where) {
  for (const TuningRow& r : rows) {
    if (!r.chosen) continue;
    for (const BaselineParams& p : BaselineGrid(kind, fps)) {
      if (BaselineParamString(p) == r.params) return p;
    }
    throw MakeError(where, "chosen setting '", r.params, "' is not in the ", BaselineName(kind), " grid");
  }
  throw MakeError(where, "no chosen setting");
}

std::string FormatTuningCsv(const std::vector<TuningRow>& rows) {
  std::ostringstream s;
  s << "protocol,method,params,val_mpjpe_mm,clips,chosen\n";
  s.precision(10);
  for (const TuningRow& r : rows) {
    s << r.protocol << "," << r.method << "," << r.params << ",";
    if (std::isfinite(r.val_mpjpe_mm)) s << r.val_mpjpe_mm;
    s << "," << r.clips << "," << (r.chosen ? 1 : 0) << "\n";
  }
  return s.str();
}

std::vector<TuningRow> ParseTuningCsv(const std::string& text, const std::string& where) {
  std::stringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != "protocol,method,params,val_mpjpe_mm,clips,chosen") {
    throw Error(where, "not a tuning table (header differs)");
  }
  std::vector<TuningRow> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    if (f.size() != 6) throw MakeError(where, "a row has ", f.size(), " fields, not 6");
    TuningRow r;
    r.protocol = f[0], r.method = f[1], r.params = f[2];
    r.val_mpjpe_mm = f[3].empty() ? NAN : std::strtod(f[3].c_str(), nullptr);
    r.clips = std::strtoll(f[4].c_str(), nullptr, 10);
    r.chosen = f[5] == "1";
    rows.push_back(r);
  }
  return rows;
}

}  // namespace mdvae
