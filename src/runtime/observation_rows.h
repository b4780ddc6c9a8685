// A joint observation read a range of frames at a time, without LibTorch: what a long clip is
// denoised from in segments (runtime/runtime_denoise.h RuntimeDenoiseInPieces, and through
// denoise/observation_source.h the LibTorch path's DenoiseInPieces), so that memory does not
// grow with its length. From a file (the .npz schema of denoise/observation.h) it reads the
// clip-wide keys (fps, betas, protocol) once and the joints and mask rows of each range as they
// are asked for (io/npz_rows.h: entries stored as np.savez writes them are read from the file
// by rows; deflated ones, np.savez_compressed, are read whole); from memory it slices a whole
// ObservationArrays. Ground-truth keys are never read: the denoiser does not read them.
#pragma once

#include <memory>
#include <string>

#include "runtime/observation_arrays.h"

namespace mdvae {

class NpzRows;

class ObservationRows {
 public:
  // A whole observation in memory, named `where` in messages.
  ObservationRows(ObservationArrays whole, std::string where);
  // An observation file. Throws mdvae::Error("<path>: ...") as ReadObservationArrays does for
  // what can be checked without reading the frames: keys, shapes, dtypes, frame rate, betas.
  static ObservationRows Open(const std::string& path);
  ~ObservationRows();
  ObservationRows(ObservationRows&&) noexcept;
  ObservationRows& operator=(ObservationRows&&) noexcept;

  int64_t num_frames() const { return frames_; }
  double fps() const { return clip_.fps; }
  const std::vector<double>& betas() const { return clip_.betas; }
  const std::string& protocol() const { return protocol_; }  // the file's 'protocol' text, or empty
  const std::string& where() const { return where_; }
  // Frames [begin, end) (clip-wide fields as the whole's). From a file the rows are checked as
  // ReadObservationArrays checks a file, a coordinate beyond reach named by its frame in the
  // whole clip. Throws "<where>: frames [b, e) outside its N frames" for a bad range.
  ObservationArrays Frames(int64_t begin, int64_t end) const;

 private:
  ObservationRows() = default;

  std::string where_;
  int64_t frames_ = 0;
  ObservationArrays clip_;  // fps and betas; from memory, the whole observation too
  std::string protocol_;
  std::unique_ptr<NpzRows> joints_, mask_;
};

}  // namespace mdvae
