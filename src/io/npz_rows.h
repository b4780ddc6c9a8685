// One array of an .npz read by ranges of rows along its first axis, so that a clip of any
// length is read a segment at a time (denoise/observation_source.h). A stored entry (np.savez)
// is located once, from the archive's directory and the entry's .npy header (only those pages
// of the file are touched), and each Read() reads its rows from the file. Its CRC-32 grows with
// the rows read from the first on, and the read that reaches the last row checks it, as
// ReadNpz does for the whole entry: a long clip read a segment at a time (overlapping ranges in
// order) is refused at its last segment, before its output is committed. Ranges read out of
// order leave the check undone. A deflated entry (np.savez_compressed) or one in Fortran
// order cannot be read by rows: it is read whole, checked as ReadNpz checks it, and sliced.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/npy.h"

namespace mdvae {

class NpzRows {
 public:
  // Throws mdvae::Error("<path>: ...") as ReadNpz does for a file that is not a readable
  // archive, "<path>: missing key 'KEY'", and "<path>: key 'KEY' ..." for an entry that is
  // not a numeric array or whose size does not match its header. A 0-d array opens (shape
  // {}, rows() 0) so that the caller can name the shape it wanted.
  NpzRows(const std::string& path, const std::string& key);

  DType dtype() const { return dtype_; }
  const std::vector<int64_t>& shape() const { return shape_; }  // the whole array's
  int64_t rows() const { return shape_.empty() ? 0 : shape_[0]; }
  // Whether Read() reads from the file (a stored entry in C order) or slices a copy.
  bool by_rows() const { return by_rows_; }
  // Rows [begin, end) (0 <= begin <= end <= rows()), shape {end - begin, shape[1:]...}.
  // Throws "<path>: key 'KEY': cannot read rows [b, e) (...)" when the file changed under it,
  // and "<path>: entry 'KEY.npy' fails its CRC-32 check (...)" on the read that completes the
  // rows read from row 0 on when their bytes are not those the archive recorded. Not safe to
  // call from two threads at once (the CRC's progress is kept).
  NpyArray Read(int64_t begin, int64_t end) const;

 private:
  std::string path_, where_;
  std::string descr_;
  DType dtype_ = DType::kFloat64;
  std::vector<int64_t> shape_;
  size_t row_bytes_ = 0;
  uint64_t data_offset_ = 0;  // of row 0 in the file
  bool by_rows_ = false;
  NpyArray whole_;            // when !by_rows_
  // When by_rows_: the entry's recorded CRC-32, and that of its header and rows [0, crc_rows_).
  std::string entry_;
  uint32_t recorded_crc_ = 0;
  mutable uint32_t crc_ = 0;
  mutable int64_t crc_rows_ = 0;
};

}  // namespace mdvae
