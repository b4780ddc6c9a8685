#include "common/thread_team.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace mdvae {
namespace {

TEST(ThreadTeam, EveryRankRunsOnceAndBarriersSeparatePhases) {
  for (int size : {1, 2, 3}) {
    ThreadTeam team(size);
    std::vector<int> runs(size, 0);
    std::vector<std::atomic<int>> phase_of(size);
    std::atomic<int> mismatches{0};
    for (int repeat = 0; repeat < 20; ++repeat) {
      team.Run([&](int rank) {
        ++runs[rank];
        for (int phase = 0; phase < 50; ++phase) {
          phase_of[rank].store(phase);
          team.Barrier();
          // After the barrier every member has written this phase and none the next one.
          for (int r = 0; r < size; ++r) {
            if (phase_of[r].load() != phase) ++mismatches;
          }
          team.Barrier();
        }
      });
    }
    EXPECT_EQ(mismatches.load(), 0) << size;
    for (int r = 0; r < size; ++r) EXPECT_EQ(runs[r], 20) << size;
  }
}

TEST(ThreadTeam, SharedTeamsAreKeptPerSize) {
  EXPECT_EQ(&SharedThreadTeam(2), &SharedThreadTeam(2));
  EXPECT_EQ(SharedThreadTeam(3).size(), 3);
}

}  // namespace
}  // namespace mdvae
