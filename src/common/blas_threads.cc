#include "common/blas_threads.h"

#include <dlfcn.h>

namespace mdvae {

bool SetBlasThreads(int threads) {
  using SetThreads = void (*)(int);
  // RTLD_DEFAULT: the symbol of whichever OpenBLAS the process already loaded (none: not set).
  const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr || threads < 1) return false;
  set(threads);
  return true;
}

}  // namespace mdvae
