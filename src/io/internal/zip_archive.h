// The zip container of .npz files: read stored / deflated entries (zip64
// included) with CRC-32 checks, and write a zip that numpy.load reads.
// Data offsets come from each entry's LOCAL header (numpy's savez writes a
// zip64 extra there that the central directory lacks).
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace mdvae {

struct ZipEntry {
  std::string name;           // e.g. "poses.npy"
  std::string data;           // uncompressed bytes (empty when in_place is set)
  std::string_view in_place = {};  // ZipReadOptions::stored_in_place: a stored entry's bytes in the archive
  bool skipped = false;       // not selected by ZipReadOptions::wanted: data not read
  // Where the entry lies in the archive (set for skipped entries too): its method (0 stored,
  // 8 deflated), the offset of its data and its size there. A reader of a stored entry's
  // rows reads them from the file at that offset (io/npz_rows.h).
  int method = 0;
  uint64_t data_offset = 0;
  uint64_t stored_size = 0;
  uint32_t crc = 0;           // the CRC-32 the directory records for the uncompressed bytes
  // The entry's uncompressed bytes, wherever they are.
  std::string_view bytes() const { return in_place.data() != nullptr ? in_place : std::string_view(data); }
};

struct ZipReadOptions {
  // Unset: every entry. Else the entries whose name it accepts are inflated and CRC-checked;
  // the others are listed (skipped) but their data is never touched. Why: a body model's
  // posedirs are 30 MB inflated that regression never reads, and inflating the whole model
  // and body cost more than the denoising (docs/denoising.md "Runtime").
  std::function<bool(const std::string& name)> wanted;
  // Entries inflated side by side on this many threads (they are independent).
  int threads = 1;
  // Stored (method 0) entries are not copied: ZipEntry::in_place views them in the archive's
  // bytes, which the caller keeps alive while it reads them (a mapped model file: one copy of
  // its weights fewer, docs/denoising.md "Runtime").
  bool stored_in_place = false;
};

// Every entry of an in-memory zip, in central-directory order. Throws
// mdvae::Error("<where>: <problem>") for a file that is not a zip, is
// truncated, lies about sizes, fails a CRC or uses an unsupported method (the
// directory's faults for every entry; data faults for the selected ones, the
// first in directory order whatever the threads).
std::vector<ZipEntry> ReadZipArchive(std::string_view bytes, const std::string& where,
                                     const ZipReadOptions& options = {});

struct ZipWriteOptions {
  bool compress = true;      // deflate (method 8) or store (method 0)
  bool force_zip64 = false;  // zip64 fields even for small files (for tests)
};

// Writes a zip archive to a stream entry by entry (fixed 1980-01-01 timestamps, so the output
// is deterministic; zip64 records where sizes or offsets need them), so that only the entry
// being added is in memory: a long clip's result is written without a second copy of it.
class ZipStreamWriter {
 public:
  ZipStreamWriter(std::ostream& out, const ZipWriteOptions& options);
  // Deflates (or stores) `data` and writes its local header and bytes. Throws
  // mdvae::Error("zip writer: ...") after Finish(). Stream errors are the caller's to check.
  void Add(const std::string& name, const std::string& data);
  // A stored (method 0) entry of `size` bytes with CRC-32 `crc` whose bytes write_data writes
  // to the stream itself: an entry assembled from files on disk (io/npz_parts_writer.h), never
  // held in memory. write_data must write exactly `size` bytes.
  void AddStored(const std::string& name, uint64_t size, uint32_t crc,
                 const std::function<void(std::ostream&)>& write_data);
  // The central directory and end records (once; later calls do nothing).
  void Finish();

 private:
  // The local header, the payload (write_payload) and the entry's central directory record.
  void AddEntry(const std::string& name, uint32_t crc, uint64_t size, uint64_t payload_size, uint16_t method,
                const std::function<void(std::ostream&)>& write_payload);
  void Write(const std::string& bytes);
  std::ostream& out_;
  ZipWriteOptions options_;
  std::string central_;  // the central directory so far
  uint64_t offset_ = 0, count_ = 0;
  bool finished_ = false;
};

// The CRC-32 of the bytes so far (`crc`, 0 to start) extended by `bytes` (zlib's crc32).
uint32_t Crc32Extend(uint32_t crc, std::string_view bytes);
// The CRC-32 of A followed by B from crc(A), crc(B) and B's length (zlib's crc32_combine): a
// writer that knows its data's CRC before the header that goes ahead of it.
uint32_t Crc32Combine(uint32_t crc_a, uint32_t crc_b, uint64_t size_b);
// mdvae::Error("<where>: entry '<name>' fails its CRC-32 check (recorded ..., computed ...)"),
// the one wording of a damaged entry whether it was read whole or by rows (io/npz_rows.h).
Error CrcMismatchError(const std::string& where, const std::string& name, uint32_t recorded, uint32_t computed);

// A complete zip archive of `entries` in memory (ZipStreamWriter into a string).
std::string BuildZipArchive(const std::vector<ZipEntry>& entries, const ZipWriteOptions& options);

}  // namespace mdvae
