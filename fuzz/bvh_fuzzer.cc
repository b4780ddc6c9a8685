// BVH text (bvh/bvh_reader.h): hierarchies of any depth, channels, motion blocks.
#include "bvh/bvh_reader.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mdvae::fuzz::ExpectParsedOrError([&] {
    (void)mdvae::ParseBvh(std::string(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
  });
  return 0;
}
