#include "io/npz.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "io/npy_header.h"
#include "io/internal/zip_archive.h"

namespace mdvae {

bool Npz::Has(const std::string& key) const { return entries_.count(key) > 0; }

const NpyArray& Npz::Get(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw Error(Where(), "missing key '" + key + "'");
  if (!it->second.unsupported.empty()) throw Error(it->second.unsupported);
  return it->second.array;
}

const NpyArray& Npz::Numeric(const std::string& key) const {
  const NpyArray& a = Get(key);
  if (a.dtype == DType::kUnicode || a.dtype == DType::kBytes) {
    throw Error(Where(), "key '" + key + "' holds the string '" + a.text + "', not a numeric array");
  }
  return a;
}

void Npz::Put(const std::string& key, Entry entry) {
  auto [it, inserted] = entries_.insert_or_assign(key, std::move(entry));
  if (inserted) keys_.push_back(key);
}

void Npz::Set(const std::string& key, NpyArray a) { Put(key, Entry{std::move(a), {}, {}}); }

std::vector<std::string> Npz::Keys() const { return keys_; }

Npz ReadNpz(const std::string& path) {
  const std::string bytes = ReadFileToString(path);
  Npz npz(path);
  for (ZipEntry& e : ReadZipArchive(bytes, path)) {
    // Like numpy.load, only members named *.npy are arrays.
    constexpr size_t kSuffix = 4;
    if (e.name.size() < kSuffix || e.name.compare(e.name.size() - kSuffix, kSuffix, ".npy") != 0) continue;
    const std::string key = e.name.substr(0, e.name.size() - kSuffix);
    Npz::Entry entry;
    try {
      entry.array = ParseNpy(e.data, path + ": key '" + key + "'");
    } catch (const UnsupportedNpyError& unsupported) {
      entry.raw_npy = std::move(e.data);
      entry.unsupported = unsupported.what();
    }
    npz.Put(key, std::move(entry));
  }
  return npz;
}

void WriteNpz(const std::string& path, const Npz& npz, bool compress) {
  ZipWriteOptions options;
  options.compress = compress;
  // Entry by entry into the temporary file: one serialised array in memory at a time.
  AtomicFileWriter file(path);
  ZipStreamWriter zip(file.stream(), options);
  for (const std::string& key : npz.keys_) {
    const Npz::Entry& e = npz.entries_.at(key);
    std::string data;
    try {
      data = e.unsupported.empty() ? SerializeNpy(e.array) : e.raw_npy;
    } catch (const Error& error) {
      throw Error(path, "key '" + key + "': " + error.what());
    }
    zip.Add(key + ".npy", data);
  }
  zip.Finish();
  file.Commit();
}

}  // namespace mdvae
