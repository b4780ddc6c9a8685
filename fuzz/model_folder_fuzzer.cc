// A denoiser model folder (runtime/runtime_model.h): the input is its checkpoint, best.npz,
// beside no denoiser.json (its settings come from the checkpoint then).
#include <filesystem>

#include "fuzz_support.h"
#include "runtime/runtime_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  const std::string path = fuzz::WriteInputFile(data, size, "model/best.npz");
  fuzz::ExpectParsedOrError([&] { (void)LoadRuntimeModel(std::filesystem::path(path).parent_path().string()); });
  return 0;
}
