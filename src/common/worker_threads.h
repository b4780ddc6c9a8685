// Fork-join over a few worker threads: fn(0) .. fn(n-1), fn(n-1) on the calling thread, the
// others on threads of their own. Every worker is joined before anything is rethrown; then the
// exception of the lowest-numbered worker that threw is rethrown (so an error names the same
// input whatever the thread timing).
#pragma once

#include <cstdint>
#include <functional>

namespace mdvae {

void RunWorkers(int64_t n, const std::function<void(int64_t worker)>& fn);

}  // namespace mdvae
