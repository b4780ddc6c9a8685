#include "eval/fast_windows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/error.h"

namespace mdvae {

void FastWindowOptions::Validate(const std::string& where) const {
  if (!(fraction > 0.0 && fraction <= 1.0)) {
    throw MakeError(where, "the fastest windows' fraction must be in (0, 1], got ", fraction);
  }
  if (frames < 3) throw MakeError(where, "windows need at least 3 frames for an acceleration, got ", frames);
}

std::vector<EvalWindow> CaseWindows(const EvalCase& c, size_t case_index, int64_t frames) {
  const torch::Tensor j = c.gt.joints.to(torch::kFloat64).contiguous();
  const int64_t n = j.size(0), joints = j.size(1);
  const double* p = j.data_ptr<double>();
  std::vector<EvalWindow> out;
  for (int64_t start = 0; start + frames <= n; start += frames) {
    double sum = 0.0;
    int64_t steps = 0;
    for (int64_t t = start + 1; t < start + frames; ++t) {
      for (int64_t k = 0; k < joints; ++k) {
        const double* a = p + ((t - 1) * joints + k) * 3;
        const double* b = p + (t * joints + k) * 3;
        const double d = std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) +
                                   (b[2] - a[2]) * (b[2] - a[2]));
        if (std::isfinite(d)) {
          sum += d;
          ++steps;
        }
      }
    }
    out.push_back({case_index, start, steps ? sum / static_cast<double>(steps) * c.fps : 0.0});
  }
  return out;
}

std::vector<EvalWindow> FastestWindows(std::vector<EvalWindow> windows, double fraction) {
  std::sort(windows.begin(), windows.end(), [](const EvalWindow& a, const EvalWindow& b) {
    if (a.gt_speed_m_s != b.gt_speed_m_s) return a.gt_speed_m_s > b.gt_speed_m_s;
    if (a.case_index != b.case_index) return a.case_index < b.case_index;
    return a.start < b.start;
  });
  const size_t keep = static_cast<size_t>(std::ceil(fraction * static_cast<double>(windows.size()) - 1e-9));
  windows.resize(std::min(windows.size(), keep));
  return windows;
}

namespace {

torch::Tensor Rows(const torch::Tensor& t, int64_t start, int64_t frames) {
  return t.defined() ? t.narrow(0, start, frames).contiguous() : t;
}

MotionSource SliceSource(const MotionSource& m, int64_t start, int64_t frames) {
  MotionSource out;
  out.joints = Rows(m.joints, start, frames);
  if (m.params.defined()) {
    out.params.poses = Rows(m.params.poses, start, frames);
    out.params.trans = Rows(m.params.trans, start, frames);
    out.params.betas = m.params.betas;
  }
  return out;
}

}  // namespace

EvalCase SliceEvalCase(const EvalCase& c, int64_t start, int64_t frames) {
  const int64_t n = c.gt.joints.size(0);
  if (start < 0 || frames < 1 || start + frames > n) {
    throw MakeError(c.name, "window [", start, ", ", start + frames, ") is outside the ", n, " frames");
  }
  EvalCase out;
  out.name = c.name;
  out.fps = c.fps;
  out.gt = SliceSource(c.gt, start, frames);
  for (const auto& [label, m] : c.rows) out.rows.emplace_back(label, SliceSource(m, start, frames));
  out.runtime_s = std::numeric_limits<double>::quiet_NaN();
  return out;
}

std::string FastWindowLabel(const std::string& label, double fraction) {
  std::ostringstream s;
  s << label << " (fastest " << fraction * 100.0 << "% windows)";
  return s.str();
}

std::vector<ReportRow> ScoreFastWindows(const EvalCase& c, const std::vector<EvalWindow>& windows,
                                        const FastWindowOptions& options, const BodyProvider& body,
                                        const FootContactOptions& contact) {
  std::vector<ReportRow> out;
  for (const EvalWindow& w : windows) {
    for (ReportRow r : ScoreEvalCase(SliceEvalCase(c, w.start, options.frames), body, contact)) {
      r.file = c.name + "@" + std::to_string(w.start);
      r.label = FastWindowLabel(r.label, options.fraction);
      out.push_back(std::move(r));
    }
  }
  return out;
}

}  // namespace mdvae
