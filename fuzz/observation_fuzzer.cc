// A denoising input (runtime/observation_arrays.h): read, checked and gap-filled.
#include "fuzz_support.h"
#include "runtime/observation_arrays.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "observation.npz");
  fuzz::ExpectParsedOrError([&] { (void)PrepareObservationArrays(ReadObservationArrays(path), path); });
  return 0;
}
