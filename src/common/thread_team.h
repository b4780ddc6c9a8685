// A fixed team of threads that run one task together, SPMD style, with a barrier between its
// phases: rank 0 is the calling thread, ranks 1.. persistent helpers. Why not RunWorkers or
// LibTorch's pool: the lean regression network (denoise/regression_network.h) splits every
// LSTM step of one clip between the cores, ~200 phases of ~5 us each, so starting threads or
// waking them through the kernel per phase would cost more than the phase. Barriers spin;
// helpers spin ~50 us after a task and then sleep on a condition variable (no idle CPU burn).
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
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  const std::function<void(int)>* task_ = nullptr;
  std::atomic<long> generation_{0};  // bumped per Run
  std::atomic<int> busy_{0};         // helpers still in the current task
  std::atomic<int> arrived_{0};
  std::atomic<long> barrier_generation_{0};
  std::atomic<bool> stop_{false};
};

// A process-wide team of `size` members (built on first use, kept until exit).
ThreadTeam& SharedThreadTeam(int size);

}  // namespace mdvae
