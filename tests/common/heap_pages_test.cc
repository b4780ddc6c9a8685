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

// What a program gets from it as the first thing of its main: checked in a fresh process (the
// test binary run again for this test alone), since in a process that has already run many tests
// the heap's top may sit below another mapping, where nothing can be reserved and 0 is the
// documented answer.
TEST(PrepareHeapForLargeReads, AdvisesWholeHugePagesOfTheReserveInAFreshProcess) {
  constexpr size_t kReserve = size_t{64} << 20;
  const std::string mode = ThpMode();
#if defined(__linux__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
  // (Under AddressSanitizer its allocator replaces glibc's: there is no heap top to advise.)
  const bool advises = mode == "madvise" || mode == "always";
#else
  const bool advises = false;
#endif
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // Exit codes: 0 as expected, 1 not whole pages, 2 more than the block, the pad and the old
  // top, 3 less than the reserve where the kernel takes the advice.
  EXPECT_EXIT(
      {
        const size_t advised = PrepareHeapForLargeReads(kReserve);
        if (advised % (size_t{2} << 20) != 0) std::_Exit(1);
        if (advised > 3 * kReserve) std::_Exit(2);
        if (advises && advised < kReserve - (size_t{4} << 20)) std::_Exit(3);
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(0), "")
      << "THP mode '" << mode << "'";
}

TEST(PrepareHeapForLargeReads, LeavesAHeapThatServesLargeBlocks) {
  const size_t advised = PrepareHeapForLargeReads(size_t{64} << 20);
  EXPECT_EQ(advised % (size_t{2} << 20), 0u);
  // Large blocks now come from the heap: written and read back whole.
  auto* block = static_cast<unsigned char*>(std::malloc(size_t{24} << 20));
  ASSERT_NE(block, nullptr);
  std::memset(block, 0x5a, size_t{24} << 20);
  EXPECT_EQ(block[0], 0x5a);
  EXPECT_EQ(block[(size_t{24} << 20) - 1], 0x5a);
  std::free(block);
}

}  // namespace
}  // namespace mdvae
