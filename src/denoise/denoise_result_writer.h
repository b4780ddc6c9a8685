// A denoised clip written piece by piece: a long clip's segments as Denoise hands them over
// (denoise/denoise.h, DenoiseInPieces), each piece's WriteDenoiseResult arrays appended by
// runtime/result_parts_writer.h, so that the file is written without the whole result in
// memory. Commit() writes the archive WriteDenoiseResult writes for the joined result, with
// the same keys, arrays and order, stored instead of deflated (as np.savez writes).
#pragma once

#include <string>

#include "denoise/denoise_result.h"
#include "runtime/result_parts_writer.h"

namespace mdvae {

class DenoiseResultWriter {
 public:
  explicit DenoiseResultWriter(const std::string& path) : path_(path), parts_(path) {}

  // Throws mdvae::Error("<path>: ...") for a piece whose arrays do not continue the earlier
  // pieces' (other widths or dtypes), or a failed write.
  void Append(const DenoiseResult& piece) { parts_.Append(DenoiseResultNpz(piece, path_), piece.joints.size(0)); }
  int64_t frames() const { return parts_.frames(); }
  // runtime_s: the clip's wall seconds (key 'runtime_s' when finite). Throws as
  // NpzPartsWriter::Commit does; nothing is at the path before it returns.
  void Commit(double runtime_s) { parts_.Commit(runtime_s); }

 private:
  std::string path_;
  ResultPartsWriter parts_;
};

}  // namespace mdvae
