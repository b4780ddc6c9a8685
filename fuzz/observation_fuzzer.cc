// A denoising input (runtime/observation_arrays.h): read, checked and gap-filled; and read by
// ranges of frames (runtime/observation_rows.h, how a long clip is read), which must give the
// whole reader's arrays whenever both read the file.
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "fuzz_support.h"
#include "runtime/observation_arrays.h"
#include "runtime/observation_rows.h"

namespace {

// The file read by two ranges of rows, joined; nullopt where it is refused.
std::optional<mdvae::ObservationArrays> ReadByRows(const std::string& path) {
  using namespace mdvae;
  std::optional<ObservationArrays> out;
  fuzz::ExpectParsedOrError([&] {
    const ObservationRows rows = ObservationRows::Open(path);
    const int64_t n = rows.num_frames(), half = n / 2;
    ObservationArrays all = half > 0 ? rows.Frames(0, half) : ObservationArrays{};
    const ObservationArrays rest = rows.Frames(half, n);
    all.frames = n;
    all.joints.insert(all.joints.end(), rest.joints.begin(), rest.joints.end());
    all.mask.insert(all.mask.end(), rest.mask.begin(), rest.mask.end());
    all.fps = rest.fps;
    all.betas = rest.betas;
    out = std::move(all);
  });
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "observation.npz");
  std::optional<ObservationArrays> whole;
  fuzz::ExpectParsedOrError([&] {
    whole = ReadObservationArrays(path);
    (void)PrepareObservationArrays(*whole, path);
  });
  const std::optional<ObservationArrays> rows = ReadByRows(path);
  if (whole && rows) {
    // NaN entries compare by their bits being NaN on both sides.
    bool same = whole->frames == rows->frames && whole->mask == rows->mask && whole->fps == rows->fps &&
                whole->betas == rows->betas && whole->joints.size() == rows->joints.size();
    for (size_t i = 0; same && i < whole->joints.size(); ++i) {
      const double a = whole->joints[i], b = rows->joints[i];
      same = a == b || (a != a && b != b);
    }
    if (!same) {
      std::fprintf(stderr, "ObservationRows read other arrays than ReadObservationArrays\n");
      std::abort();
    }
  }
  return 0;
}
