#include "runtime/result_parts_writer.h"

#include <cmath>
#include <set>

#include "io/npz.h"

namespace mdvae {
namespace {

// The keys of a result .npz that hold the clip, not its frames.
bool ClipWide(const std::string& key) {
  static const std::set<std::string> keys = {"betas", "gender", "mocap_framerate", "decoded_betas", "fps",
                                             "runtime_s"};
  return keys.count(key) > 0;
}

}  // namespace

ResultPartsWriter::ResultPartsWriter(const std::string& path) : parts_(path) {}

void ResultPartsWriter::Append(const Npz& piece, int64_t frames) {
  for (const std::string& key : piece.Keys()) {
    if (!ClipWide(key)) {
      parts_.Append(key, piece.Get(key));
    } else if (frames_ == 0 && key != "runtime_s") {
      parts_.Set(key, piece.Get(key));
    }
  }
  frames_ += frames;
}

void ResultPartsWriter::Commit(double runtime_s) {
  if (std::isfinite(runtime_s)) parts_.Set("runtime_s", NpyArray::FromDoubles({}, {runtime_s}));
  parts_.Commit();
}

}  // namespace mdvae
