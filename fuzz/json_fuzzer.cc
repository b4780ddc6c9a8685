// The JSON readers: the flat JSON of configs, a prior config (configs/*.json), a denoiser's
// denoiser.json and a joint map (--joint_map). The first byte picks the reader, so that one
// corpus of JSON seeds serves all four.
#include "config/denoiser_config.h"
#include "config/dvae_config.h"
#include "config/flat_json.h"
#include "fitting/joint_map.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace mdvae;
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  fuzz::ExpectParsedOrError([&] {
    switch (data[0] % 4) {
      case 0: (void)ParseFlatJson(text, "fuzz.json"); break;
      case 1: (void)DvaeConfigFromJson(text, "config.json"); break;
      case 2: (void)DenoiserConfigFromJson(text, "denoiser.json"); break;
      default: {
        const JointMap map = ParseJointMap(text, "map.json");
        // What it writes, it reads back.
        if (ParseJointMap(JointMapToJson(map), "round trip").entries.size() != map.entries.size()) std::abort();
      }
    }
  });
  return 0;
}
