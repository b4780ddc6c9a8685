// Reading part of an .npz: only the arrays a caller needs are inflated, checked and parsed,
// on one or more threads. What the runtime reads a model and a body with: the open body's
// posedirs alone are 30 MB inflated that regression never reads, and reading every array of
// the model and the body cost more than denoising the sample (docs/denoising.md "Runtime").
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/npz.h"

namespace mdvae {

class MappedFile;

struct NpzReadOptions {
  std::function<bool(const std::string& key)> wanted;  // unset: every key
  int threads = 1;                                      // entries inflated side by side
  // The file mapped without populating it: only the pages of the directory and of the keys
  // read are touched (a few small keys of a long clip's file, denoise/observation_source.h,
  // where a populated map would hold the whole file in the resident set while it is read).
  bool map_lazily = false;
};

// ReadNpz's checks and messages for the keys read; the others' keys go to `skipped` (may be
// null), in file order, so that a caller can still require them. An entry of an unsupported
// dtype that is read throws its "unsupported ..." error here.
Npz ReadNpzSelected(const std::string& path, const NpzReadOptions& options,
                    std::vector<std::string>* skipped = nullptr);

// A stored float32 array ('<f4', C order) of a mapped .npz, where it lies in the mapping: not
// copied, so the pages a reader touches are the page cache's, not fresh memory to be faulted
// in and cleared (a fresh process reading the 42 MB shipped denoiser spent most of its start
// doing that; docs/denoising.md "Runtime"). `data` is unaligned in general (a zip entry's data
// starts anywhere): read it with memcpy or hand it to BLAS.
struct NpzFloatView {
  std::vector<int64_t> shape;
  const float* data = nullptr;
};

struct NpzSelectedViews {
  std::shared_ptr<const MappedFile> file;      // keeps every view valid
  std::map<std::string, NpzFloatView> float32;  // the selected keys viewable in place
  Npz arrays;  // the other selected keys (text, other dtypes, Fortran order, deflated), parsed
};

// ReadNpzSelected's checks (CRC, header, sizes) and messages, with the viewable entries viewed.
NpzSelectedViews ReadNpzSelectedViews(const std::string& path, const NpzReadOptions& options);

}  // namespace mdvae
