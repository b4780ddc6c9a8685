#include "common/heap_pages.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace mdvae {
namespace {

// The kernel's transparent-huge-page mode, the bracketed word of its settings line.
std::string ThpMode() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  const size_t open = line.find('['), close = line.find(']');
  return open == std::string::npos || close == std::string::npos ? "" : line.substr(open + 1, close - open - 1);
}

TEST(PrepareHeapForLargeReads, AdvisesWholeHugePagesOfTheReserveAndTheHeapStillWorks) {
  constexpr size_t kReserve = size_t{64} << 20;
  const size_t advised = PrepareHeapForLargeReads(kReserve);
  EXPECT_EQ(advised % (size_t{2} << 20), 0u);
  EXPECT_LE(advised, 3 * kReserve);  // the block, the pad, and what the top already held
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  // (Under AddressSanitizer its allocator replaces glibc's: there is no heap top to advise,
  // and 0 is the answer.)
  const std::string mode = ThpMode();
  if (mode == "madvise" || mode == "always") {
    EXPECT_GE(advised, kReserve - (size_t{4} << 20)) << mode;
  }
#endif
  // Large blocks now come from the advised heap: written and read back whole.
  auto* block = static_cast<unsigned char*>(std::malloc(size_t{24} << 20));
  ASSERT_NE(block, nullptr);
  std::memset(block, 0x5a, size_t{24} << 20);
  EXPECT_EQ(block[0], 0x5a);
  EXPECT_EQ(block[(size_t{24} << 20) - 1], 0x5a);
  std::free(block);
}

}  // namespace
}  // namespace mdvae
