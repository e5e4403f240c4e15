#include "rl/acting_windows.h"

#include <vector>

#include "gtest/gtest.h"
#include "rl/replay_buffer.h"

namespace ctxrl::rl {
namespace {

TEST(ActingWindowsTest, PaddingThenTheLastKTransitionsOldestFirst) {
  ActingWindows windows(/*num_envs=*/2, /*window=*/2, /*observation_dim=*/1, /*action_dim=*/1);
  const std::vector<double> first = {5}, second = {6};
  windows.Pad(0, first);
  windows.Pad(1, second);
  TransitionBatch batch;
  windows.Fill(batch);
  ASSERT_EQ(batch.window_observations.shape(), tensor::Shape({2, 2, 1}));
  // padding: the first observation as s and s', zero action and reward
  EXPECT_EQ(batch.window_observations.ToVector(), (std::vector<float>{5, 5, 6, 6}));
  EXPECT_EQ(batch.window_next_observations.ToVector(), (std::vector<float>{5, 5, 6, 6}));
  EXPECT_EQ(batch.window_actions.ToVector(), (std::vector<float>{0, 0, 0, 0}));

  // three transitions into instance 0: the window keeps the last two, oldest first
  for (double t = 0; t < 3; ++t) {
    const std::vector<double> obs = {5 + t}, act = {t + 1}, next = {6 + t};
    windows.Push(0, {obs, act, 10 * t, next, 1.0});
  }
  windows.Fill(batch);
  EXPECT_EQ(batch.window_observations.ToVector(), (std::vector<float>{6, 7, 6, 6}));
  EXPECT_EQ(batch.window_actions.ToVector(), (std::vector<float>{2, 3, 0, 0}));
  EXPECT_EQ(batch.window_rewards.ToVector(), (std::vector<float>{10, 20, 0, 0}));
  EXPECT_EQ(batch.window_next_observations.ToVector(), (std::vector<float>{7, 8, 6, 6}));
  // the same tokens as replay prefix views (an episode's warm-up)
  const std::vector<TransitionView> views = windows.Views(0);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].observation[0], 6);
  EXPECT_EQ(views[1].action[0], 3);
}

TEST(ActingWindowsTest, StateRestoresEveryTokenAndRefusesOtherSizes) {
  ActingWindows windows(2, 3, 1, 1), restored(2, 3, 1, 1);
  windows.Pad(0, std::vector<double>{1});
  windows.Pad(1, std::vector<double>{2});
  const std::vector<double> obs = {4}, act = {0.5}, next = {5};
  windows.Push(1, {obs, act, 7.0, next, 1.0, /*first=*/true});
  ActingWindowsState state;
  windows.SaveState(&state);
  ASSERT_TRUE(restored.RestoreState(state).ok());
  TransitionBatch a, b;
  windows.Fill(a);
  restored.Fill(b);
  EXPECT_EQ(a.window_observations.ToVector(), b.window_observations.ToVector());
  EXPECT_EQ(a.window_actions.ToVector(), b.window_actions.ToVector());
  EXPECT_EQ(a.window_rewards.ToVector(), b.window_rewards.ToVector());
  EXPECT_EQ(a.window_firsts.ToVector(), b.window_firsts.ToVector());
  ActingWindows wider(2, 3, 2, 1);
  EXPECT_EQ(wider.RestoreState(state).code(), absl::StatusCode::kInvalidArgument);
}

TEST(ActingWindowsTest, WindowZeroFillsNothing) {
  ActingWindows windows(3, 0, 2, 1);
  const std::vector<double> obs = {1, 2}, act = {0};
  windows.Pad(0, obs);
  windows.Push(0, {obs, act, 1.0, obs, 1.0});
  TransitionBatch batch;
  windows.Fill(batch);
  EXPECT_FALSE(batch.window_observations.defined());
  EXPECT_TRUE(windows.Views(0).empty());
}

}  // namespace
}  // namespace ctxrl::rl
