// A denoised clip written piece by piece: a long clip's segments as Denoise hands them over
// (denoise/denoise.h, DenoiseInPieces), so that the file is written without the whole result
// in memory. Each piece's per-frame arrays are appended to the file's arrays
// (io/npz_parts_writer.h); the clip-wide ones (betas, gender, rates) come from the first
// piece. Commit() writes the archive WriteDenoiseResult writes for the joined result, with
// the same keys, arrays and order, stored instead of deflated (as np.savez writes).
#pragma once

#include <string>

#include "denoise/denoise_result.h"
#include "io/npz_parts_writer.h"

namespace mdvae {

class DenoiseResultWriter {
 public:
  explicit DenoiseResultWriter(const std::string& path);

  // Throws mdvae::Error("<path>: ...") for a piece whose arrays do not continue the earlier
  // pieces' (other widths or dtypes), or a failed write.
  void Append(const DenoiseResult& piece);
  int64_t frames() const { return frames_; }
  // runtime_s: the clip's wall seconds (key 'runtime_s' when finite). Throws as
  // NpzPartsWriter::Commit does; nothing is at the path before it returns.
  void Commit(double runtime_s);

 private:
  std::string path_;
  NpzPartsWriter parts_;
  int64_t frames_ = 0;
};

}  // namespace mdvae
