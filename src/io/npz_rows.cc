#include "io/npz_rows.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "common/error.h"
#include "common/mapped_file.h"
#include "io/internal/zip_archive.h"
#include "io/npy_header.h"
#include "io/npz_select.h"

namespace mdvae {
namespace {

int64_t Product(const std::vector<int64_t>& shape, size_t from) {
  int64_t n = 1;
  for (size_t i = from; i < shape.size(); ++i) n *= shape[i];
  return n;
}

// The numeric array of `shape` holding `data`, parsed as a .npy of `descr` would be (byte
// order, bool values and dtype support all as ParseNpy has them).
NpyArray ParseRows(const std::string& descr, const std::vector<int64_t>& shape, const std::string& data,
                   const std::string& where) {
  return ParseNpy(FormatNpyHeader(descr, false, shape) + data, where);
}

// The check of an entry once all its rows are counted (at open for one of 0 rows, else at the
// read that reaches the last row).
void CheckEntryCrc(const std::string& path, const std::string& entry, uint32_t recorded, uint32_t computed) {
  if (computed != recorded) throw CrcMismatchError(path, entry, recorded, computed);
}

}  // namespace

NpzRows::NpzRows(const std::string& path, const std::string& key)
    : path_(path), where_(path + ": key '" + key + "'") {
  const std::string entry = key + ".npy";
  const ZipEntry* found = nullptr;
  std::vector<ZipEntry> entries;
  {
    // Mapped lazily: the directory and the entry's header are the only pages read.
    const MappedFile file(path, /*populate=*/false);
    ZipReadOptions zip;
    zip.wanted = [](const std::string&) { return false; };
    entries = ReadZipArchive(file.bytes(), path, zip);
    for (const ZipEntry& e : entries) {
      if (e.name == entry) found = &e;
    }
    if (found == nullptr) throw Error(path, "missing key '" + key + "'");
    if (found->method == 0) {
      const std::string_view data = file.bytes().substr(found->data_offset, found->stored_size);
      const NpyHeader header = ParseNpyHeader(data.substr(0, std::min<size_t>(data.size(), 1 << 16)), where_);
      descr_ = header.descr;
      shape_ = header.shape;
      if (!header.fortran_order && !shape_.empty()) {
        std::vector<int64_t> no_rows = shape_;
        no_rows[0] = 0;
        dtype_ = ParseRows(descr_, no_rows, "", where_).dtype;  // throws for an unsupported dtype
      }
      // Text is read whole below, where it is refused as ReadNpz refuses it.
      if (!header.fortran_order && !shape_.empty() && dtype_ != DType::kUnicode && dtype_ != DType::kBytes) {
        row_bytes_ = static_cast<size_t>(Product(shape_, 1)) * DTypeItemSize(dtype_);
        // Compared by division: a lying header's product may not fit 64 bits.
        const uint64_t held = found->stored_size - std::min<uint64_t>(found->stored_size, header.data_offset);
        const auto rows = static_cast<uint64_t>(shape_[0]);
        const bool fits = row_bytes_ == 0 ? held == 0 : held % row_bytes_ == 0 && held / row_bytes_ == rows;
        if (!fits) {
          throw MakeError(where_, "declares shape ", ShapeRepr(shape_), " but holds ", held, " bytes of data");
        }
        data_offset_ = found->data_offset + header.data_offset;
        by_rows_ = true;
        entry_ = entry;
        recorded_crc_ = found->crc;
        crc_ = Crc32Extend(0, data.substr(0, header.data_offset));
        if (rows == 0) CheckEntryCrc(path_, entry_, recorded_crc_, crc_);
      }
    }
  }
  if (by_rows_) return;
  NpzReadOptions read;
  read.wanted = [&](const std::string& k) { return k == key; };
  whole_ = ReadNpzSelected(path, read).Numeric(key);
  dtype_ = whole_.dtype;
  shape_ = whole_.shape;
  row_bytes_ = static_cast<size_t>(Product(shape_, 1)) * DTypeItemSize(dtype_);
}

NpyArray NpzRows::Read(int64_t begin, int64_t end) const {
  if (shape_.empty()) throw Error(where_, "is a 0-d array, it has no rows");
  if (begin < 0 || end < begin || end > rows()) {
    throw MakeError(where_, "rows [", begin, ", ", end, ") outside its ", rows(), " rows");
  }
  std::vector<int64_t> shape = shape_;
  shape[0] = end - begin;
  if (!by_rows_) {
    return NpyArray::FromBytes(dtype_, shape, whole_.data.data() + static_cast<size_t>(begin) * row_bytes_);
  }
  std::string data(static_cast<size_t>(end - begin) * row_bytes_, '\0');
  std::ifstream in(path_, std::ios::binary);
  errno = 0;
  in.seekg(static_cast<std::streamoff>(data_offset_ + static_cast<uint64_t>(begin) * row_bytes_));
  in.read(data.data(), static_cast<std::streamsize>(data.size()));
  if (!in || static_cast<size_t>(in.gcount()) != data.size()) {
    throw MakeError(where_, "cannot read rows [", begin, ", ", end, ") (",
                    errno != 0 ? std::strerror(errno) : "the file is shorter than it was", ")");
  }
  if (begin <= crc_rows_ && crc_rows_ < end) {
    // Only the rows beyond those already counted: segments overlap by their margins.
    crc_ = Crc32Extend(crc_, std::string_view(data).substr(static_cast<size_t>(crc_rows_ - begin) * row_bytes_));
    crc_rows_ = end;
    if (crc_rows_ == rows()) CheckEntryCrc(path_, entry_, recorded_crc_, crc_);
  }
  return ParseRows(descr_, shape, data, where_);
}

}  // namespace mdvae
