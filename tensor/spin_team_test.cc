#include "tensor/spin_team.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace ctxrl::tensor {
namespace {

TEST(SpinTeamTest, EveryPartRunsOncePerRunOnItsOwnThread) {
  SpinTeam team(3, /*spin_microseconds=*/50);
  ASSERT_EQ(team.num_threads(), 3);
  for (int round = 0; round < 2000; ++round) {
    std::vector<int> runs(3, 0);
    std::vector<std::thread::id> ids(3);
    team.Run([&](int part) {
      ++runs[static_cast<size_t>(part)];
      ids[static_cast<size_t>(part)] = std::this_thread::get_id();
    });
    ASSERT_EQ(runs, std::vector<int>({1, 1, 1})) << round;
    ASSERT_EQ(ids[0], std::this_thread::get_id());
    ASSERT_NE(ids[1], ids[0]);
    ASSERT_NE(ids[2], ids[1]);
    // now and then a pause long enough for the helpers to fall asleep
    if (round % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

TEST(SpinTeamTest, OneThreadRunsInline) {
  SpinTeam team(1);
  int part_seen = -1;
  team.Run([&](int part) { part_seen = part; });
  EXPECT_EQ(part_seen, 0);
}

}  // namespace
}  // namespace ctxrl::tensor
