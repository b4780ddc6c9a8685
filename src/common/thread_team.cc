#include "common/thread_team.h"

#include <chrono>
#include <map>
#include <memory>

namespace mdvae {
namespace {

// How long a waiting member spins before it sleeps. The spin is a plain load loop, with no
// PAUSE and no sched_yield: on this project's VM either one handed the core to the hypervisor
// and a 12 us phase between two barriers took 106 us instead of 13 us (measured).
constexpr auto kSpinLimit = std::chrono::microseconds(200);

// Spins while `waiting()`, then sleeps on `cv` (its waker changes the condition under `mutex`
// and notifies when `sleepers` > 0): a loaded machine's descheduled member costs a sleep, not
// a core.
template <typename Waiting>
void WaitWhile(const Waiting& waiting, std::mutex& mutex, std::condition_variable& cv, std::atomic<int>& sleepers) {
  const auto until = std::chrono::steady_clock::now() + kSpinLimit;
  for (int spins = 0; waiting(); ++spins) {
    if ((spins & 255) == 255 && std::chrono::steady_clock::now() > until) {
      std::unique_lock<std::mutex> lock(mutex);
      sleepers.fetch_add(1);
      cv.wait(lock, [&] { return !waiting(); });
      sleepers.fetch_sub(1);
      return;
    }
  }
}

}  // namespace

ThreadTeam::ThreadTeam(int size) : size_(size < 1 ? 1 : size) {
  for (int r = 1; r < size_; ++r) helpers_.emplace_back([this, r] { HelperLoop(r); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    generation_.fetch_add(1);
  }
  cv_.notify_all();
  for (auto& t : helpers_) t.join();
}

void ThreadTeam::HelperLoop(int rank) {
  long seen = 0;
  for (;;) {
    WaitWhile([&] { return generation_.load(std::memory_order_acquire) == seen; }, mutex_, cv_, sleepers_);
    if (stop_.load()) return;
    seen = generation_.load(std::memory_order_acquire);
    (*task_)(rank);
    Barrier();  // Run returns once every member is past its task
  }
}

void ThreadTeam::Run(const std::function<void(int)>& task) {
  if (size_ == 1) {
    task(0);
    return;
  }
  std::lock_guard<std::mutex> run(run_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  if (sleepers_.load() > 0) cv_.notify_all();
  task(0);
  Barrier();
}

void ThreadTeam::Barrier() {
  if (size_ == 1) return;
  const long generation = barrier_generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
    arrived_.store(0, std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      barrier_generation_.fetch_add(1, std::memory_order_acq_rel);
    }
    if (sleepers_.load() > 0) cv_.notify_all();
    return;
  }
  WaitWhile([&] { return barrier_generation_.load(std::memory_order_acquire) == generation; }, mutex_, cv_,
            sleepers_);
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
