// The BLAS's own thread count. LibTorch's at::set_num_threads sizes its intra-op pool but not
// OpenBLAS's (Debian's LibTorch links libopenblas.so.0, whose threads then spin beside ours):
// measured on one 1-s clip, `--threads 1` used 42 ms of CPU for 21 ms of wall time, and with a
// second job on the machine took 47 ms instead of 21 ms.
#pragma once

namespace mdvae {

// Sets OpenBLAS's thread count when OpenBLAS is loaded (found at run time, so any other BLAS
// is left alone). Returns whether it was set.
bool SetBlasThreads(int threads);

}  // namespace mdvae
