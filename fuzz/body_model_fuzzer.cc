// A body model file (runtime/body_arrays.h): read, and its rest joints and skeleton built.
#include "fuzz_support.h"
#include "runtime/body_arrays.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "body.npz");
  fuzz::ExpectParsedOrError([&] {
    const BodyArrays body = ReadBodyArrays(path);
    (void)body.Basis(22);
    (void)body.Skeleton();
  });
  return 0;
}
