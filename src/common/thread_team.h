// A fixed team of threads that run one task together, SPMD style, with a barrier between its
// phases: rank 0 is the calling thread, ranks 1.. persistent helpers. Why not RunWorkers or
// LibTorch's pool: the lean regression network (denoise/internal/regression_network.h) splits every
// LSTM step of one clip between the cores, ~200 phases of ~5 us each, so starting threads or
// waking them through the kernel per phase would cost more than the phase. A waiting member
// (at a barrier, or a helper between tasks) spins up to 200 us and then sleeps on a condition
// variable: no idle CPU burn, and a descheduled member on a loaded machine costs a sleep.
// A task must not throw between barriers (the others would wait forever): validate first.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mdvae {

class ThreadTeam {
 public:
  explicit ThreadTeam(int size);  // size >= 1 members
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }
  // task(rank) on every member; returns when all are done. One Run at a time (others wait).
  void Run(const std::function<void(int rank)>& task);
  // Inside a task: returns once every member has reached it.
  void Barrier();

 private:
  void HelperLoop(int rank);

  const int size_;
  std::vector<std::thread> helpers_;
  std::mutex run_mutex_;  // serialises Run
  // Sleeping members wait on cv_; every change they wait for is made under mutex_.
  std::mutex mutex_;
  std::condition_variable cv_;
  std::atomic<int> sleepers_{0};
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<long> generation_{0};  // bumped per Run
  std::atomic<int> arrived_{0};
  std::atomic<long> barrier_generation_{0};
  std::atomic<bool> stop_{false};
};

// A process-wide team of `size` members (built on first use, kept until exit).
ThreadTeam& SharedThreadTeam(int size);

}  // namespace mdvae
