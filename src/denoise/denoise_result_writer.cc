#include "denoise/denoise_result_writer.h"

#include <cmath>
#include <set>

#include "io/npz.h"
#include "io_torch/npy_tensor.h"

namespace mdvae {
namespace {

// The keys of DenoiseResultNpz that hold the clip, not its frames.
bool ClipWide(const std::string& key) {
  static const std::set<std::string> keys = {"betas", "gender", "mocap_framerate", "decoded_betas", "fps",
                                             "runtime_s"};
  return keys.count(key) > 0;
}

}  // namespace

DenoiseResultWriter::DenoiseResultWriter(const std::string& path) : path_(path), parts_(path) {}

void DenoiseResultWriter::Append(const DenoiseResult& piece) {
  const Npz npz = DenoiseResultNpz(piece, path_);
  for (const std::string& key : npz.Keys()) {
    if (!ClipWide(key)) {
      parts_.Append(key, npz.Get(key));
    } else if (frames_ == 0 && key != "runtime_s") {
      parts_.Set(key, npz.Get(key));
    }
  }
  frames_ += piece.joints.size(0);
}

void DenoiseResultWriter::Commit(double runtime_s) {
  if (std::isfinite(runtime_s)) parts_.Set("runtime_s", NpyArray::FromDoubles({}, {runtime_s}));
  parts_.Commit();
}

}  // namespace mdvae
