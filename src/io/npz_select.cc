#include "io/npz_select.h"

#include <cstdint>

#include "common/mapped_file.h"
#include "io/npy.h"
#include "io/npy_header.h"
#include "io/internal/zip_archive.h"

namespace mdvae {
namespace {

constexpr size_t kNpySuffix = 4;  // ".npy": like numpy.load, only such members are arrays
bool IsNpy(const std::string& name) {
  return name.size() >= kNpySuffix && name.compare(name.size() - kNpySuffix, kNpySuffix, ".npy") == 0;
}

ZipReadOptions ZipOptionsOf(const NpzReadOptions& options) {
  ZipReadOptions zip;
  zip.threads = options.threads;
  zip.stored_in_place = true;
  if (options.wanted) {
    zip.wanted = [wanted = options.wanted](const std::string& name) {
      return IsNpy(name) && wanted(name.substr(0, name.size() - kNpySuffix));
    };
  }
  return zip;
}

// The entry's float32 C-order data where it lies, or nullptr when it is anything else (then
// ParseNpy reads it, with its own checks and messages).
const float* FloatDataInPlace(const ZipEntry& e, const std::string& where, std::vector<int64_t>* shape) {
  if (e.in_place.data() == nullptr) return nullptr;
  const NpyHeader header = ParseNpyHeader(e.in_place, where);
  if (header.descr != "<f4" || (header.fortran_order && header.shape.size() > 1)) return nullptr;
  uint64_t numel = 1;
  for (const int64_t d : header.shape) {
    if (d < 0 || (d > 0 && numel > UINT64_MAX / 4 / static_cast<uint64_t>(d))) return nullptr;
    numel *= static_cast<uint64_t>(d);
  }
  if (e.in_place.size() - header.data_offset != numel * 4) return nullptr;
  *shape = header.shape;
  return reinterpret_cast<const float*>(e.in_place.data() + header.data_offset);
}

}  // namespace

Npz ReadNpzSelected(const std::string& path, const NpzReadOptions& options, std::vector<std::string>* skipped) {
  // Mapped, and stored entries parsed where they lie: their bytes are copied once, into the
  // arrays (a model's float32 weights are stored, not deflated).
  const MappedFile file(path, /*populate=*/!options.map_lazily);
  Npz npz(path);
  for (ZipEntry& e : ReadZipArchive(file.bytes(), path, ZipOptionsOf(options))) {
    if (!IsNpy(e.name)) continue;
    const std::string key = e.name.substr(0, e.name.size() - kNpySuffix);
    if (e.skipped) {
      if (skipped) skipped->push_back(key);
      continue;
    }
    npz.Set(key, ParseNpy(e.bytes(), path + ": key '" + key + "'"));
  }
  return npz;
}

NpzSelectedViews ReadNpzSelectedViews(const std::string& path, const NpzReadOptions& options) {
  NpzSelectedViews out;
  auto file = std::make_shared<const MappedFile>(path, /*populate=*/!options.map_lazily);
  out.arrays = Npz(path);
  for (ZipEntry& e : ReadZipArchive(file->bytes(), path, ZipOptionsOf(options))) {
    if (!IsNpy(e.name) || e.skipped) continue;
    const std::string key = e.name.substr(0, e.name.size() - kNpySuffix);
    const std::string where = path + ": key '" + key + "'";
    NpzFloatView view;
    view.data = FloatDataInPlace(e, where, &view.shape);
    if (view.data != nullptr) {
      out.float32.emplace(key, std::move(view));
    } else {
      out.arrays.Set(key, ParseNpy(e.bytes(), where));
    }
  }
  out.file = std::move(file);
  return out;
}

}  // namespace mdvae
