// The heap of a short-lived process that reads tens of megabytes (a model's weights) and is
// gone in a fraction of a second. With glibc's defaults each large block is a fresh mmap whose
// every 4 KB page faults in zeroed on first touch, and in a virtual machine a page fault is
// expensive: reading the 12 MB regression model made ~15,000 of them, half of mdvae-denoise's
// wall time (docs/denoising.md "Runtime"). PrepareHeapForLargeReads keeps large blocks on the
// heap, reuses freed memory instead of handing it back, and reserves `reserve_bytes` of heap
// at once, advised for transparent huge pages (2 MB pages where the kernel's THP setting is
// "madvise" or "always"; a no-op where it is "never"). What glibc's
// GLIBC_TUNABLES=glibc.malloc.hugetlb=1 does, without asking the user to set it.
#pragma once

#include <cstddef>

namespace mdvae {

// Call once at the start of main. Returns the bytes advised (0 where nothing could be): about
// reserve_bytes plus what the heap's top already held, in whole 2 MB pages.
size_t PrepareHeapForLargeReads(size_t reserve_bytes);

// Hands the heap's free pages back to the system (glibc's malloc_trim). Why: a process that
// frees one large working set after another (a long clip's segments, denoise/denoise.h
// DenoiseInPieces) would otherwise, with the heap kept as above, hold the fragments they leave
// (a 300,000-frame clip, 34 segments: peak 393 MiB without, 381 with; bench/long_clip_memory.sh).
// Cheap next to a segment's work; a no-op elsewhere.
void ReleaseFreeHeap();

}  // namespace mdvae
