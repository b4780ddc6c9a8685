// .npy headers and data (io/npy.h): any bytes parse or throw one line; an array that parses
// serialises back to bytes that parse to the same array.
#include <cstdlib>

#include "fuzz_support.h"
#include "io/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  fuzz::ExpectParsedOrError([&] {
    const NpyArray a = ParseNpy(std::string(reinterpret_cast<const char*>(data), size), "fuzz.npy");
    if (DTypeItemSize(a.dtype) > 0) (void)a.ToDoubles("fuzz.npy");
    const NpyArray b = ParseNpy(SerializeNpy(a), "round trip");
    if (b.dtype != a.dtype || b.shape != a.shape || b.data != a.data || b.text != a.text) std::abort();
  });
  return 0;
}
