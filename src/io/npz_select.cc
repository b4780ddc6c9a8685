#include "io/npz_select.h"

#include "common/mapped_file.h"
#include "io/npy.h"
#include "io/internal/zip_archive.h"

namespace mdvae {

Npz ReadNpzSelected(const std::string& path, const NpzReadOptions& options, std::vector<std::string>* skipped) {
  // Mapped, and stored entries parsed where they lie: their bytes are copied once, into the
  // arrays (a model's float32 weights are stored, not deflated).
  const MappedFile file(path, /*populate=*/!options.map_lazily);
  // Like numpy.load, only members named *.npy are arrays.
  constexpr size_t kSuffix = 4;
  const auto is_npy = [](const std::string& name) {
    return name.size() >= kSuffix && name.compare(name.size() - kSuffix, kSuffix, ".npy") == 0;
  };
  ZipReadOptions zip;
  zip.threads = options.threads;
  zip.stored_in_place = true;
  if (options.wanted) {
    zip.wanted = [&](const std::string& name) {
      return is_npy(name) && options.wanted(name.substr(0, name.size() - kSuffix));
    };
  }
  Npz npz(path);
  for (ZipEntry& e : ReadZipArchive(file.bytes(), path, zip)) {
    if (!is_npy(e.name)) continue;
    const std::string key = e.name.substr(0, e.name.size() - kSuffix);
    if (e.skipped) {
      if (skipped) skipped->push_back(key);
      continue;
    }
    npz.Set(key, ParseNpy(e.bytes(), path + ": key '" + key + "'"));
  }
  return npz;
}

}  // namespace mdvae
