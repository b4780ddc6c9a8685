// An .npz whose per-frame arrays arrive in pieces along their first axis (a long clip
// denoised segment by segment, denoise/denoise_result_writer.h): each piece's rows go to a
// temporary file of their own beside the output, and Commit() assembles the archive from
// those files (stored entries, as np.savez writes them), so memory holds one piece of each
// array, never the whole. Atomic like WriteNpz: nothing at `path` before Commit(), and the
// temporaries ("<path>.part<k>.tmp.<pid>") are removed whatever happens short of a kill
// (RemoveStaleTemporaries clears a killed writer's).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/npy.h"

namespace mdvae {

class AtomicFileWriter;

class NpzPartsWriter {
 public:
  explicit NpzPartsWriter(std::string path);
  ~NpzPartsWriter();
  NpzPartsWriter(const NpzPartsWriter&) = delete;
  NpzPartsWriter& operator=(const NpzPartsWriter&) = delete;

  // Appends `rows` (shape [n, ...], numeric) to `key`'s array: the first call fixes the dtype
  // and the shape after the first axis, later ones must match. Throws mdvae::Error("<path>:
  // key 'KEY': ...") for a mismatch, a 0-d or text array, a key already Set, or a failed write
  // (a full disk: the message says why).
  void Append(const std::string& key, const NpyArray& rows);
  // A whole array, written as it is (a later Set of the key replaces it). Throws for a key
  // already appended to.
  void Set(const std::string& key, NpyArray array);
  // Rows appended to `key` so far (0 for a key never appended to).
  int64_t rows(const std::string& key) const;
  // Writes the archive (keys in the order they first came) and renames it into place; the
  // temporaries are removed. Throws mdvae::Error("<path>: ...") when a write fails (any
  // previous file at `path` is unchanged) or after an earlier Commit().
  void Commit();

 private:
  struct Key {
    std::string name;
    bool appended = false;
    NpyArray whole;                    // Set: the array
    DType dtype = DType::kFloat64;     // Append: the rows' dtype and their shape after axis 0
    std::vector<int64_t> row_shape;
    int64_t rows = 0;
    uint32_t crc = 0;                  // of the rows written so far, kept as they come
    uint64_t bytes = 0;
    std::unique_ptr<AtomicFileWriter> part;  // never committed: its temporary holds the rows
  };
  Key& KeyNamed(const std::string& name);
  const Key* Find(const std::string& name) const;

  std::string path_;
  std::vector<std::unique_ptr<Key>> keys_;
  bool committed_ = false;
};

}  // namespace mdvae
