// A one-line progress bar on stderr for long loops (training epochs): position,
// caller-supplied fields (loss terms), items/s and ETA. Redrawn at most every
// 0.25 s with '\r'; disabled bars print nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace mdvae {

// "label [#####.....] done/total fields | rate unit/s ETA m:ss", without '\r' or '\n'.
std::string RenderProgressLine(const std::string& label, int64_t done, int64_t total,
                               const std::string& fields, double rate, const std::string& unit,
                               double eta_seconds, int bar_width = 20);
// "m:ss" below an hour, "h:mm:ss" above; "?" for a negative or non-finite value.
std::string FormatDuration(double seconds);

class ProgressBar {
 public:
  // `unit` names the items counted for the rate ("win" -> "win/s").
  ProgressBar(std::string label, int64_t total, bool enabled, std::string unit = "win",
              std::ostream* out = nullptr);
  ~ProgressBar();
  // done: steps finished out of total; items: items processed so far (for the rate).
  void Update(int64_t done, int64_t items, const std::string& fields);
  // Draws the final state and ends the line.
  void Finish(const std::string& fields);

 private:
  void Draw(const std::string& fields, bool force);

  std::string label_, unit_;
  int64_t total_, done_ = 0, items_ = 0;
  bool enabled_, finished_ = false;
  std::ostream* out_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace mdvae
