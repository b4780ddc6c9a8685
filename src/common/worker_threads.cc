#include "common/worker_threads.h"

#include <exception>
#include <thread>
#include <vector>

namespace mdvae {

void RunWorkers(int64_t n, const std::function<void(int64_t worker)>& fn) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  const auto run = [&](int64_t w) {
    try {
      fn(w);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  for (int64_t w = 0; w + 1 < n; ++w) threads.emplace_back(run, w);
  run(n - 1);
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace mdvae
