// A joint observation read a range of frames at a time: what DenoiseInPieces
// (denoise/denoise.h) reads a long clip with, so that memory does not grow with its length.
// From memory it slices a whole Observation; a file is read by runtime/observation_rows.h (the
// clip-wide keys once, the joints and mask rows of each range as they are asked for, ground
// truth never), whose arrays become the Observation's tensors.
#pragma once

#include <memory>
#include <string>

#include "denoise/observation.h"

namespace mdvae {

class ObservationRows;

class ObservationSource {
 public:
  // A whole observation in memory (checked by ValidateObservation, naming `where`).
  ObservationSource(Observation whole, std::string where);
  // An observation file. Throws mdvae::Error("<path>: ...") as ReadObservation does for what
  // can be checked without reading the frames: keys, shapes, dtypes, frame rate, betas.
  static ObservationSource Open(const std::string& path);
  ~ObservationSource();
  ObservationSource(ObservationSource&&) noexcept;
  ObservationSource& operator=(ObservationSource&&) noexcept;

  int64_t num_frames() const { return frames_; }
  double fps() const { return fps_; }
  const std::string& where() const { return where_; }
  // Frames [begin, end) as an Observation (clip-wide fields as the whole's, mask bool, joints
  // float64), checked as ReadObservation checks a file; a coordinate beyond reach is named by
  // its frame in the whole clip.
  Observation Frames(int64_t begin, int64_t end) const;

 private:
  ObservationSource() = default;

  std::string where_;
  int64_t frames_ = 0;
  double fps_ = 0;
  Observation whole_;                     // from memory
  std::unique_ptr<ObservationRows> rows_;  // from a file
};

}  // namespace mdvae
