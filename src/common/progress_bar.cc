#include "common/progress_bar.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace mdvae {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int64_t s = static_cast<int64_t>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld:%02lld", static_cast<long long>(s / 3600),
                  static_cast<long long>(s / 60 % 60), static_cast<long long>(s % 60));
  } else {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld", static_cast<long long>(s / 60),
                  static_cast<long long>(s % 60));
  }
  return buf;
}

std::string RenderProgressLine(const std::string& label, int64_t done, int64_t total,
                               const std::string& fields, double rate, const std::string& unit,
                               double eta_seconds, int bar_width) {
  std::ostringstream s;
  const double frac = total > 0 ? std::min(1.0, static_cast<double>(done) / total) : 0.0;
  const int filled = static_cast<int>(frac * bar_width);
  s << label << " [" << std::string(filled, '#') << std::string(bar_width - filled, '.') << "] "
    << done << "/" << total;
  if (!fields.empty()) s << " " << fields;
  char r[32];
  std::snprintf(r, sizeof(r), "%.1f", rate);
  s << " | " << r << " " << unit << "/s ETA " << FormatDuration(eta_seconds);
  return s.str();
}

ProgressBar::ProgressBar(std::string label, int64_t total, bool enabled, std::string unit,
                         std::ostream* out)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(enabled),
      out_(out ? out : &std::cerr), start_(std::chrono::steady_clock::now()), last_draw_() {}

ProgressBar::~ProgressBar() {
  if (enabled_ && !finished_ && done_ > 0) *out_ << "\n" << std::flush;
}

void ProgressBar::Update(int64_t done, int64_t items, const std::string& fields) {
  done_ = done;
  items_ = items;
  Draw(fields, false);
}

void ProgressBar::Finish(const std::string& fields) {
  Draw(fields, true);
  if (enabled_) *out_ << "\n" << std::flush;
  finished_ = true;
}

void ProgressBar::Draw(const std::string& fields, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(250)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? items_ / elapsed : 0.0;
  const double eta = done_ > 0 ? elapsed * (total_ - done_) / done_ : -1.0;
  // "\033[K" clears what a longer previous line left behind.
  *out_ << "\r" << RenderProgressLine(label_, done_, total_, fields, rate, unit_, eta) << "\033[K"
        << std::flush;
}

}  // namespace mdvae
