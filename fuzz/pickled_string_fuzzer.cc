// The pickle interpreter for object-array strings (io/internal/pickled_string.h).
#include "fuzz_support.h"
#include "io/internal/pickled_string.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mdvae::fuzz::ExpectParsedOrError([&] {
    (void)mdvae::ExtractPickledString(std::string(reinterpret_cast<const char*>(data), size), "fuzz.npy");
  });
  return 0;
}
