// .npz archives (io/npz.h over the zip reader: stored and deflated entries, zip64): any file
// reads or throws one line, and every array it lists can be asked for its values.
#include "fuzz_support.h"
#include "io/npz.h"
#include "io/npz_select.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "input.npz");
  fuzz::ExpectParsedOrError([&] {
    const Npz npz = ReadNpz(path);
    for (const std::string& key : npz.Keys()) {
      fuzz::ExpectParsedOrError([&] {
        const NpyArray& a = npz.Get(key);
        if (DTypeItemSize(a.dtype) > 0) (void)a.ToDoubles(key);
      });
    }
  });
  return 0;
}
