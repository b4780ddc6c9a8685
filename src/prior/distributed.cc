#include "prior/distributed.h"

#include <cstdlib>

#include "common/error.h"

// Debian's libtorch is built with Gloo (the symbols are in libtorch_cpu) but its
// CMake config does not export the definition that enables the header.
#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO
#endif
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>
#if defined(USE_C10D_NCCL)  // a CUDA LibTorch: NCCL for CUDA tensors
#include <torch/csrc/distributed/c10d/ProcessGroupNCCL.hpp>
#endif

namespace mdvae {
namespace {

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  if (*end != '\0') throw MakeError(name, "'", v, "' is not an integer");
  return static_cast<int>(n);
}

}  // namespace

DistributedOptions DistributedOptionsFromEnvironment() {
  DistributedOptions o;
  o.world_size = EnvInt("WORLD_SIZE", 1);
  o.rank = EnvInt("RANK", 0);
  o.master_port = EnvInt("MASTER_PORT", o.master_port);
  if (const char* a = std::getenv("MASTER_ADDR"); a != nullptr && *a != '\0') o.master_addr = a;
  if (o.world_size < 1) throw MakeError("WORLD_SIZE", "must be >= 1, got ", o.world_size);
  if (o.rank < 0 || o.rank >= o.world_size) {
    throw MakeError("RANK", o.rank, " is outside [0, WORLD_SIZE = ", o.world_size, ")");
  }
  if (o.master_port < 1 || o.master_port > 65535) {
    throw MakeError("MASTER_PORT", o.master_port, " is not a TCP port");
  }
  return o;
}

std::pair<int64_t, int64_t> ShardOfBatch(int64_t batch_rows, int rank, int world_size) {
  const int64_t base = batch_rows / world_size, extra = batch_rows % world_size;
  const int64_t begin = rank * base + std::min<int64_t>(rank, extra);
  return {begin, begin + base + (rank < extra ? 1 : 0)};
}

struct DistributedContext::Impl {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroup> group;
};

DistributedContext::DistributedContext(const DistributedOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  if (options_.world_size == 1) return;  // nothing to talk to
  try {
    c10d::TCPStoreOptions so;
    so.port = static_cast<uint16_t>(options_.master_port);
    so.isServer = options_.rank == 0;
    so.numWorkers = options_.world_size;
    so.waitWorkers = true;
    so.timeout = options_.timeout;
    impl_->store = c10::make_intrusive<c10d::TCPStore>(options_.master_addr, so);
#if defined(USE_C10D_NCCL)
    if (torch::cuda::is_available()) {  // untested here: Debian's LibTorch is CPU-only
      impl_->group = c10::make_intrusive<c10d::ProcessGroupNCCL>(impl_->store, options_.rank,
                                                                 options_.world_size);
      return;
    }
#endif
    auto go = c10d::ProcessGroupGloo::Options::create(options_.timeout);
    // A loopback master means a one-machine job: bind Gloo there too. Otherwise
    // GLOO_SOCKET_IFNAME picks the interface, or the hostname's address is used.
    const char* ifname = std::getenv("GLOO_SOCKET_IFNAME");
    if (ifname != nullptr && *ifname != '\0') {
      go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForInterface(ifname));
    } else if (options_.master_addr == "127.0.0.1" || options_.master_addr == "localhost") {
      go->devices.push_back(c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1"));
    } else {
      go->devices.push_back(c10d::ProcessGroupGloo::createDefaultDevice());
    }
    go->threads = 1;
    impl_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(impl_->store, options_.rank,
                                                                options_.world_size, go);
  } catch (const std::exception& e) {
    std::string what = e.what();
    what = what.substr(0, what.find('\n'));
    throw MakeError("MASTER_ADDR", "cannot join ", options_.world_size, " ranks at ",
                    options_.master_addr, ":", options_.master_port, " as rank ", options_.rank,
                    ": ", what);
  }
}

DistributedContext::~DistributedContext() = default;

void DistributedContext::AverageGradients(const std::vector<torch::Tensor>& parameters) {
  if (options_.world_size == 1) return;
  // One flat buffer: a single all-reduce instead of one per parameter.
  std::vector<torch::Tensor> grads;
  for (const auto& p : parameters) {
    grads.push_back(p.grad().defined() ? p.grad().reshape({-1}) : torch::zeros({p.numel()}, p.options()));
  }
  std::vector<torch::Tensor> flat{torch::cat(grads)};
  impl_->group->allreduce(flat)->wait();
  flat[0].div_(options_.world_size);
  int64_t offset = 0;
  torch::NoGradGuard no_grad;
  for (auto p : parameters) {
    const auto g = flat[0].narrow(0, offset, p.numel()).view(p.sizes());
    if (p.grad().defined()) {
      p.mutable_grad().copy_(g);
    } else {
      p.mutable_grad() = g.clone();
    }
    offset += p.numel();
  }
}

void DistributedContext::Broadcast(const std::vector<torch::Tensor>& tensors) {
  if (options_.world_size == 1) return;
  torch::NoGradGuard no_grad;
  for (auto t : tensors) {
    std::vector<torch::Tensor> one{t.detach()};
    impl_->group->broadcast(one)->wait();
  }
}

std::vector<double> DistributedContext::SumOverRanks(const std::vector<double>& values) {
  if (options_.world_size == 1 || values.empty()) return values;
  std::vector<torch::Tensor> t{torch::tensor(values, torch::kFloat64)};
  impl_->group->allreduce(t)->wait();
  const auto c = t[0].contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

bool DistributedContext::AnyRank(bool flag) {
  if (options_.world_size == 1) return flag;
  return SumOverRanks({flag ? 1.0 : 0.0})[0] > 0.5;
}

void DistributedContext::Barrier() {
  if (options_.world_size == 1) return;
  impl_->group->barrier()->wait();
}

}  // namespace mdvae
