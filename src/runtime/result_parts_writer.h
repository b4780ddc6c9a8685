// A denoised clip's .npz written piece by piece: a long clip's segments as they are denoised
// (runtime/runtime_denoise.h RuntimeDenoiseInPieces, denoise/denoise.h DenoiseInPieces), so
// that the file is written without the whole result in memory. Each piece comes as the .npz
// its result alone would be written as (WriteResultArrays's, WriteDenoiseResult's keys); its
// per-frame arrays are appended to the file's arrays (io/npz_parts_writer.h), the clip-wide
// ones (betas, gender, rates) come from the first piece. Commit() writes the archive the joined
// result would be written as, the same keys, arrays and order, stored instead of deflated (as
// np.savez writes).
#pragma once

#include <cstdint>
#include <string>

#include "io/npz_parts_writer.h"

namespace mdvae {

class Npz;

class ResultPartsWriter {
 public:
  explicit ResultPartsWriter(const std::string& path);

  // `piece`: the result .npz of the next `frames` frames. Throws mdvae::Error("<path>: ...")
  // for arrays that do not continue the earlier pieces' (other widths or dtypes), or a
  // failed write.
  void Append(const Npz& piece, int64_t frames);
  int64_t frames() const { return frames_; }
  // runtime_s: the clip's wall seconds (key 'runtime_s' when finite). Throws as
  // NpzPartsWriter::Commit does; nothing is at the path before it returns.
  void Commit(double runtime_s);

 private:
  NpzPartsWriter parts_;
  int64_t frames_ = 0;
};

}  // namespace mdvae
