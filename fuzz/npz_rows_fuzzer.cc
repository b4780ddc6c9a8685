// An array of an .npz read by rows (io/npz_rows.h), as a long clip's joints and mask are: the
// entry located from the directory and its header alone, then ranges of rows read from the
// file (stored) or sliced (deflated). A lying header must be refused before any read.
#include "fuzz_support.h"
#include "io/npz_rows.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "rows.npz");
  for (const char* key : {"joints", "mask"}) {
    fuzz::ExpectParsedOrError([&] {
      const NpzRows rows(path, key);
      const int64_t n = rows.rows();
      (void)rows.Read(0, std::min<int64_t>(n, 16));
      (void)rows.Read(n / 2, n);
    });
  }
  return 0;
}
