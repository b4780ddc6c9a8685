// Data-parallel training on c10d: one process (or thread) per rank, joined through
// a TCPStore at MASTER_ADDR:MASTER_PORT. Each rank computes gradients on its own
// disjoint shard of every batch; AverageGradients all-reduces them so that every rank
// takes the same optimizer step as one process on the whole batch. Rank 0 alone
// writes checkpoints and metrics.
// Backend: Gloo on this CPU LibTorch; a CUDA LibTorch build would use NCCL
// (compile-time guard in distributed.cc, untested here).
#pragma once

#include <torch/torch.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mdvae {

struct DistributedOptions {
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  int rank = 0;
  int world_size = 1;
  std::chrono::milliseconds timeout{std::chrono::minutes(5)};
};

// From MASTER_ADDR, MASTER_PORT, RANK, WORLD_SIZE. Returns world_size 1 when
// WORLD_SIZE is unset; throws mdvae::Error("<VARIABLE>: ...") for malformed values
// or a rank outside [0, WORLD_SIZE).
DistributedOptions DistributedOptionsFromEnvironment();

// Rows [begin, end) of a batch of `batch_rows` rows that `rank` of `world_size` trains on:
// contiguous, disjoint, covering the batch, sizes differing by at most one.
std::pair<int64_t, int64_t> ShardOfBatch(int64_t batch_rows, int rank, int world_size);

class DistributedContext {
 public:
  // Connects to the other ranks (blocks until all world_size ranks have joined, or
  // throws mdvae::Error("MASTER_ADDR: ...") after options.timeout).
  explicit DistributedContext(const DistributedOptions& options);
  ~DistributedContext();
  DistributedContext(const DistributedContext&) = delete;
  DistributedContext& operator=(const DistributedContext&) = delete;

  int rank() const { return options_.rank; }
  int world_size() const { return options_.world_size; }
  bool is_main() const { return options_.rank == 0; }

  // grad <- sum over ranks of grad / world_size, for every parameter that has one
  // (a parameter without a gradient contributes zeros).
  void AverageGradients(const std::vector<torch::Tensor>& parameters);
  // Copies rank 0's values into every rank's tensors (initial weights).
  void Broadcast(const std::vector<torch::Tensor>& tensors);
  // Elementwise sum of `values` over ranks (loss sums for metrics).
  std::vector<double> SumOverRanks(const std::vector<double>& values);
  // True on every rank if it is true on any (a stop request seen by one rank).
  bool AnyRank(bool flag);
  void Barrier();

 private:
  struct Impl;
  DistributedOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mdvae
