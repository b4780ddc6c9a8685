#include "io/npz_parts_writer.h"

#include <cerrno>
#include <cstring>
#include <fstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "io/internal/zip_archive.h"
#include "io/npy_header.h"

namespace mdvae {
namespace {

constexpr size_t kCopyChunk = size_t{1} << 20;

// Calls `use` with each chunk of the file at `path`, in order.
template <typename Use>
void ForEachChunk(const std::string& path, const std::string& where, Use use) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(where, "cannot read back its temporary file '" + path + "'");
  std::string chunk(kCopyChunk, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<size_t>(in.gcount());
    if (got > 0) use(std::string_view(chunk.data(), got));
  }
  if (in.bad()) throw Error(where, "cannot read back its temporary file '" + path + "'");
}

}  // namespace

NpzPartsWriter::NpzPartsWriter(std::string path) : path_(std::move(path)) {}

NpzPartsWriter::~NpzPartsWriter() = default;  // each part's AtomicFileWriter removes its temporary

const NpzPartsWriter::Key* NpzPartsWriter::Find(const std::string& name) const {
  for (const auto& k : keys_) {
    if (k->name == name) return k.get();
  }
  return nullptr;
}

NpzPartsWriter::Key& NpzPartsWriter::KeyNamed(const std::string& name) {
  if (const Key* k = Find(name)) return *const_cast<Key*>(k);
  keys_.push_back(std::make_unique<Key>());
  keys_.back()->name = name;
  return *keys_.back();
}

void NpzPartsWriter::Append(const std::string& key, const NpyArray& rows) {
  const std::string where = path_ + ": key '" + key + "'";
  if (committed_) throw Error(where, "appended after Commit()");
  if (rows.dtype == DType::kUnicode || rows.dtype == DType::kBytes || rows.shape.empty()) {
    throw Error(where, "only numeric arrays of at least one axis can be appended");
  }
  const std::vector<int64_t> row_shape(rows.shape.begin() + 1, rows.shape.end());
  const bool is_new = Find(key) == nullptr;
  Key& k = KeyNamed(key);
  if (!is_new && !k.appended) throw Error(where, "was Set as a whole array, cannot be appended to");
  if (is_new) {
    k.appended = true;
    k.dtype = rows.dtype;
    k.row_shape = row_shape;
    k.part = std::make_unique<AtomicFileWriter>(path_ + ".part" + std::to_string(keys_.size() - 1));
  } else if (k.dtype != rows.dtype || k.row_shape != row_shape) {
    throw Error(where, "rows of " + DTypeName(rows.dtype) + " " + ShapeRepr(rows.shape) + " do not continue " +
                           DTypeName(k.dtype) + " rows of shape " + ShapeRepr(k.row_shape));
  }
  std::ofstream& out = k.part->stream();
  errno = 0;  // so that a failed write's reason is its own
  out.write(reinterpret_cast<const char*>(rows.data.data()), static_cast<std::streamsize>(rows.data.size()));
  out.flush();
  if (!out) {
    const int why = errno;
    throw Error(where, std::string("cannot write its rows (") + (why != 0 ? std::strerror(why) : "disk full?") +
                           "); any previous file is unchanged");
  }
  k.rows += rows.shape[0];
  // The entry's CRC grows with its rows, so that Commit() reads each temporary once, to copy it.
  const std::string_view written(reinterpret_cast<const char*>(rows.data.data()), rows.data.size());
  k.crc = Crc32Extend(k.crc, written);
  k.bytes += written.size();
}

void NpzPartsWriter::Set(const std::string& key, NpyArray array) {
  const std::string where = path_ + ": key '" + key + "'";
  if (committed_) throw Error(where, "set after Commit()");
  const Key* existing = Find(key);
  if (existing != nullptr && existing->appended) throw Error(where, "has appended rows, cannot be Set whole");
  KeyNamed(key).whole = std::move(array);
}

int64_t NpzPartsWriter::rows(const std::string& key) const {
  const Key* k = Find(key);
  return k != nullptr ? k->rows : 0;
}

void NpzPartsWriter::Commit() {
  if (committed_) throw Error(path_, "committed twice");
  committed_ = true;
  ZipWriteOptions options;
  options.compress = false;  // stored: the entries are copied from disk, never held whole
  AtomicFileWriter file(path_);
  ZipStreamWriter zip(file.stream(), options);
  for (const auto& k : keys_) {
    const std::string entry = k->name + ".npy";
    if (!k->appended) {
      zip.Add(entry, SerializeNpy(k->whole));
      continue;
    }
    std::vector<int64_t> shape{k->rows};
    shape.insert(shape.end(), k->row_shape.begin(), k->row_shape.end());
    const std::string header = FormatNpyHeader(DTypeName(k->dtype), false, shape);
    const std::string& part = k->part->temporary_path();
    const uint64_t size = header.size() + k->bytes;
    const uint32_t crc = Crc32Combine(Crc32Extend(0, header), k->crc, k->bytes);
    zip.AddStored(entry, size, crc, [&](std::ostream& out) {
      out.write(header.data(), static_cast<std::streamsize>(header.size()));
      ForEachChunk(part, path_, [&](std::string_view bytes) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      });
    });
    k->part.reset();  // its temporary is removed as soon as it is copied
  }
  zip.Finish();
  file.Commit();
  keys_.clear();
}

}  // namespace mdvae
