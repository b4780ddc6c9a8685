// Reading part of an .npz: only the arrays a caller needs are inflated, checked and parsed,
// on one or more threads. What the runtime reads a model and a body with: the open body's
// posedirs alone are 30 MB inflated that regression never reads, and reading every array of
// the model and the body cost more than denoising the sample (docs/denoising.md "Runtime").
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "io/npz.h"

namespace mdvae {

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

}  // namespace mdvae
