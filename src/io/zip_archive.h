// The zip container of .npz files: read stored / deflated entries (zip64
// included) with CRC-32 checks, and write a zip that numpy.load reads.
// Data offsets come from each entry's LOCAL header (numpy's savez writes a
// zip64 extra there that the central directory lacks).
#pragma once

#include <string>
#include <vector>

namespace mdvae {

struct ZipEntry {
  std::string name;  // e.g. "poses.npy"
  std::string data;  // uncompressed bytes
};

// Every entry of an in-memory zip, in central-directory order. Throws
// mdvae::Error("<where>: <problem>") for a file that is not a zip, is
// truncated, lies about sizes, fails a CRC or uses an unsupported method.
std::vector<ZipEntry> ReadZipArchive(const std::string& bytes, const std::string& where);

struct ZipWriteOptions {
  bool compress = true;      // deflate (method 8) or store (method 0)
  bool force_zip64 = false;  // zip64 fields even for small files (for tests)
};

// A complete zip archive of `entries` (fixed 1980-01-01 timestamps, so the
// output is deterministic). Zip64 records appear where sizes need them.
std::string BuildZipArchive(const std::vector<ZipEntry>& entries, const ZipWriteOptions& options);

}  // namespace mdvae
