#include "prior/distributed.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <thread>

#include "motion/motion_test_helpers.h"
#include "prior/dvae_loss.h"
#include "prior/motion_dvae.h"
#include "prior/prior_test_util.h"

namespace mdvae {
namespace {

using testing::ErrorOf;

// A TCP port nobody listens on right now (bound to port 0, then released).
int FreePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

void CopyWeights(MotionDvae from, MotionDvae to) {
  torch::NoGradGuard g;
  const auto src = from->named_parameters();
  for (auto& item : to->named_parameters()) item.value().copy_(src[item.key()]);
}

TEST(DistributedTest, ShardsAreContiguousDisjointAndCoverTheBatch) {
  EXPECT_EQ(ShardOfBatch(10, 0, 3), (std::pair<int64_t, int64_t>{0, 4}));
  EXPECT_EQ(ShardOfBatch(10, 1, 3), (std::pair<int64_t, int64_t>{4, 7}));
  EXPECT_EQ(ShardOfBatch(10, 2, 3), (std::pair<int64_t, int64_t>{7, 10}));
  EXPECT_EQ(ShardOfBatch(1, 1, 2), (std::pair<int64_t, int64_t>{1, 1}));
}

TEST(DistributedTest, EnvironmentIsValidated) {
  unsetenv("WORLD_SIZE");
  unsetenv("RANK");
  EXPECT_EQ(DistributedOptionsFromEnvironment().world_size, 1);
  setenv("WORLD_SIZE", "2", 1);
  setenv("RANK", "2", 1);
  EXPECT_EQ(ErrorOf([] { DistributedOptionsFromEnvironment(); }),
            "RANK: 2 is outside [0, WORLD_SIZE = 2)");
  setenv("RANK", "x", 1);
  EXPECT_EQ(ErrorOf([] { DistributedOptionsFromEnvironment(); }), "RANK: 'x' is not an integer");
  setenv("RANK", "1", 1);
  setenv("MASTER_PORT", "4242", 1);
  setenv("MASTER_ADDR", "10.0.0.1", 1);
  const DistributedOptions o = DistributedOptionsFromEnvironment();
  EXPECT_EQ(o.rank, 1);
  EXPECT_EQ(o.master_port, 4242);
  EXPECT_EQ(o.master_addr, "10.0.0.1");
  for (const char* v : {"WORLD_SIZE", "RANK", "MASTER_PORT", "MASTER_ADDR"}) unsetenv(v);
}

// Two ranks (threads) on uneven shards (5 + 4 rows): the averaged gradients equal the
// gradient of the mean loss over the union, computed by one process.
TEST(DistributedTest, AveragedGradientsEqualOneProcessOnTheUnion) {
  const DvaeConfig c = prior_test::TinyConfig();
  torch::manual_seed(11);
  MotionDvae reference(c);
  MotionDvae ranks[2] = {MotionDvae(c), MotionDvae(c)};
  // float64, so that the 1e-6 comparison measures the reduction, not float32 rounding.
  reference->to(torch::kFloat64);
  for (auto& m : ranks) {
    m->to(torch::kFloat64);
    CopyWeights(reference, m);
  }
  const auto batch = torch::randn({9, c.window + 1, c.state_dim}, torch::kFloat64);
  DvaeLossOptions loss;
  loss.kl_weight = 0.5;

  DvaeLoss(reference->Forward(batch, false), batch, loss).total.backward();

  DistributedOptions o;
  o.master_port = FreePort();
  o.world_size = 2;
  o.timeout = std::chrono::seconds(60);
  std::string errors[2];
  auto run = [&](int rank) {
    try {
      DistributedOptions mine = o;
      mine.rank = rank;
      DistributedContext ctx(mine);
      const auto [s0, s1] = ShardOfBatch(batch.size(0), rank, 2);
      const auto shard = batch.slice(0, s0, s1);
      const auto t = DvaeLoss(ranks[rank]->Forward(shard, false), shard, loss).total;
      (t * (static_cast<double>((s1 - s0) * 2) / batch.size(0))).backward();
      ctx.AverageGradients(ranks[rank]->parameters());
      const auto sums = ctx.SumOverRanks({1.0 + rank});
      if (sums[0] != 3.0) errors[rank] = "SumOverRanks gave " + std::to_string(sums[0]);
      if (ctx.AnyRank(rank == 1) != true) errors[rank] = "AnyRank";
      ctx.Barrier();
    } catch (const std::exception& e) {
      errors[rank] = e.what();
    }
  };
  std::thread t0(run, 0), t1(run, 1);
  t0.join();
  t1.join();
  ASSERT_EQ(errors[0], "");
  ASSERT_EQ(errors[1], "");
  const auto ref = reference->named_parameters();
  for (int r = 0; r < 2; ++r) {
    for (const auto& item : ranks[r]->named_parameters()) {
      const auto& g_ref = ref[item.key()].grad();
      ASSERT_TRUE(item.value().grad().defined()) << item.key();
      EXPECT_LT(testing::MaxAbsDiff(item.value().grad(), g_ref), 1e-6) << item.key();
    }
  }
}

}  // namespace
}  // namespace mdvae
