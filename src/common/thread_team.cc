#include "common/thread_team.h"

#include <chrono>
#include <map>
#include <memory>

namespace mdvae {
namespace {

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

}  // namespace

ThreadTeam::ThreadTeam(int size) : size_(size < 1 ? 1 : size) {
  for (int r = 1; r < size_; ++r) helpers_.emplace_back([this, r] { HelperLoop(r); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

void ThreadTeam::HelperLoop(int rank) {
  long seen = 0;
  for (;;) {
    // Spin a little first: a clip's next task usually follows within microseconds.
    const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
    while (generation_.load(std::memory_order_acquire) == seen && !stop_.load() &&
           std::chrono::steady_clock::now() < spin_until) {
      CpuRelax();
    }
    if (generation_.load(std::memory_order_acquire) == seen) {
      std::unique_lock<std::mutex> lock(wake_mutex_);
      wake_.wait(lock, [&] { return stop_.load() || generation_.load(std::memory_order_acquire) != seen; });
    }
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    (*task_)(rank);
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void ThreadTeam::Run(const std::function<void(int)>& task) {
  if (size_ == 1) {
    task(0);
    return;
  }
  std::lock_guard<std::mutex> run(run_mutex_);
  busy_.store(size_ - 1);
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    task_ = &task;
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  task(0);
  for (int spins = 0; busy_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < 4000) {
      CpuRelax();
    } else {
      std::this_thread::yield();
    }
  }
}

void ThreadTeam::Barrier() {
  if (size_ == 1) return;
  const long generation = barrier_generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_generation_.fetch_add(1, std::memory_order_acq_rel);
    return;
  }
  // Spin briefly, then yield: on a loaded machine the member we wait for may have no core.
  for (int spins = 0; barrier_generation_.load(std::memory_order_acquire) == generation; ++spins) {
    if (spins < 4000) {
      CpuRelax();
    } else {
      std::this_thread::yield();
    }
  }
}

ThreadTeam& SharedThreadTeam(int size) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<ThreadTeam>> teams;
  std::lock_guard<std::mutex> lock(mutex);
  auto& team = teams[size];
  if (!team) team = std::make_unique<ThreadTeam>(size);
  return *team;
}

}  // namespace mdvae
