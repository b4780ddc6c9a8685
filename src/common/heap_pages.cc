#include "common/heap_pages.h"

#include <cstdint>
#include <cstdlib>

#if defined(__linux__) && defined(__GLIBC__)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace mdvae {

size_t PrepareHeapForLargeReads(size_t reserve_bytes) {
#if defined(__linux__) && defined(__GLIBC__)
  // Large blocks from the heap (not one mmap each), and freed memory kept for reuse.
  mallopt(M_MMAP_THRESHOLD, 512 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // A block of reserve_bytes from the heap's top, freed at once: the heap grows to hold it (and
  // M_TOP_PAD more), and the freed block stays in the top, unused, for the reads to come. One
  // madvise covers it all. Address space only: pages are backed when first touched.
  mallopt(M_TOP_PAD, static_cast<int>(reserve_bytes));
  void* probe = std::malloc(reserve_bytes);
  if (probe == nullptr) return 0;
  const auto begin_at = reinterpret_cast<uintptr_t>(probe);
  std::free(probe);
  const auto heap_end = reinterpret_cast<uintptr_t>(sbrk(0));
  constexpr uintptr_t kHugePage = uintptr_t{2} << 20;
  const uintptr_t begin = (begin_at + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t end = heap_end & ~(kHugePage - 1);
  // Outside the heap (an mmap despite the threshold) or nothing whole: nothing to advise.
  if (heap_end < begin_at || end <= begin) return 0;
  if (madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) return 0;
  return static_cast<size_t>(end - begin);
#else
  (void)reserve_bytes;
  return 0;
#endif
}

void ReleaseFreeHeap() {
#if defined(__linux__) && defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace mdvae
