#include "rl/replay_buffer.h"

#include <set>
#include <utility>
#include <vector>

#include "base/rng.h"
#include "gtest/gtest.h"

namespace ctxrl::rl {
namespace {

// Observations encode (context, episode, step): obs = {context, 100 * episode + step}; the
// transition at step t has action {t + 1} (never 0, unlike padding), reward t and
// next_obs = {context, 100 * episode + t + 1}.
struct Filler {
  MultiContextReplayBuffer& buffer;
  void Episode(int context, int episode, int length, double terminal_discount = 1.0) {
    const std::vector<double> first = {double(context), 100.0 * episode};
    buffer.StartEpisode(context, first);
    for (int t = 0; t < length; ++t) {
      const std::vector<double> obs = {double(context), 100.0 * episode + t};
      const std::vector<double> next = {double(context), 100.0 * episode + t + 1};
      const std::vector<double> action = {t + 1.0};
      buffer.Add(context,
                 {obs, action, double(t), next, t + 1 == length ? terminal_discount : 1.0});
    }
  }
};

ReplayBufferOptions Options(int contexts, int64_t capacity, int window) {
  ReplayBufferOptions options;
  options.num_contexts = contexts;
  options.capacity_per_context = capacity;
  options.observation_dim = 2;
  options.action_dim = 1;
  options.window = window;
  return options;
}

TEST(ReplayBufferTest, WindowIsThePreviousTransitionsOfTheSameEpisodeOrPadding) {
  const int k = 3, length = 5;
  MultiContextReplayBuffer buffer(Options(2, 1000, k));
  Filler fill{buffer};
  for (int e = 0; e < 4; ++e) {
    fill.Episode(0, e, length);
    fill.Episode(1, e, length);
  }
  Rng rng(1);
  int padded = 0, real = 0;
  for (int draw = 0; draw < 50; ++draw) {
    TransitionBatch b = buffer.Sample(8, rng);
    ASSERT_EQ(b.window_observations.dim(1), k);
    for (int64_t row = 0; row < b.size(); ++row) {
      const int episode = static_cast<int>(b.observations.at(row, 1)) / 100;
      const int t = static_cast<int>(b.observations.at(row, 1)) % 100;
      ASSERT_EQ(b.actions.at(row, 0), t + 1.0f);
      for (int i = 0; i < k; ++i) {
        const int64_t w = row * k + i;
        const float obs = b.window_observations.data()[w * 2 + 1];
        const float act = b.window_actions.data()[w];
        const float next = b.window_next_observations.data()[w * 2 + 1];
        const int step = t - k + i;  // the step this window slot stands for
        if (step >= 0) {
          ++real;
          EXPECT_EQ(obs, 100.0f * episode + step) << "row " << row << " slot " << i;
          EXPECT_EQ(act, step + 1.0f);
          EXPECT_EQ(next, 100.0f * episode + step + 1);
          EXPECT_LT(step, t);  // never the transition itself
        } else {
          ++padded;  // before the episode start: padding from this episode's first obs
          EXPECT_EQ(obs, 100.0f * episode);
          EXPECT_EQ(next, 100.0f * episode);
          EXPECT_EQ(act, 0.0f);
          EXPECT_EQ(b.window_rewards.data()[w], 0.0f);
        }
      }
    }
  }
  EXPECT_GT(padded, 0);
  EXPECT_GT(real, 0);
}

TEST(ReplayBufferTest, WarmUpRolloutIsTheFirstTransitionsWindow) {
  const int k = 2;
  MultiContextReplayBuffer buffer(Options(1, 100, k));
  // warm-up tokens marked with obs -1, -2 and action 7, 8
  const std::vector<double> w0 = {0, -1}, w0n = {0, -2}, w1 = {0, -2}, w1n = {0, -3};
  const std::vector<double> a0 = {7}, a1 = {8};
  buffer.StartEpisode(
      0, std::vector<TransitionView>{{w0, a0, 0.5, w0n, 1.0}, {w1, a1, 0.25, w1n, 1.0}});
  const std::vector<double> s = {0, 0}, s1 = {0, 1}, act = {1};
  buffer.Add(0, {s, act, 1.0, s1, 1.0});
  ASSERT_EQ(buffer.NumSampleable(0), 1);
  Rng rng(3);
  TransitionBatch b = buffer.Sample(1, rng);
  EXPECT_EQ(b.window_observations.ToVector(), (std::vector<float>{0, -1, 0, -2}));
  EXPECT_EQ(b.window_actions.ToVector(), (std::vector<float>{7, 8}));
  EXPECT_EQ(b.window_rewards.ToVector(), (std::vector<float>{0.5f, 0.25f}));
  EXPECT_EQ(b.window_next_observations.ToVector(), (std::vector<float>{0, -2, 0, -3}));
}

TEST(ReplayBufferTest, EpisodeStartsAreFlaggedInTheTransitionAndItsWindow) {
  const int k = 2;
  MultiContextReplayBuffer buffer(Options(1, 100, k));
  const std::vector<double> w0 = {0, -1}, w1 = {0, -2}, s0 = {0, 0}, s1 = {0, 1}, act = {1};
  // a warm-up rollout (itself starting after a reset), then the episode's first transition
  buffer.StartEpisode(0, std::vector<TransitionView>{{w0, act, 0.0, w1, 1.0, /*first=*/true},
                                                      {w1, act, 0.0, s0, 1.0, false}});
  buffer.Add(0, {s0, act, 0.0, s1, 1.0, /*first=*/true});
  Rng rng(4);
  const TransitionBatch b = buffer.Sample(1, rng);
  EXPECT_EQ(b.firsts.ToVector(), (std::vector<float>{1}));
  EXPECT_EQ(b.window_firsts.ToVector(), (std::vector<float>{1, 0}));
  // padding: its first token stands for the reset
  MultiContextReplayBuffer padded(Options(1, 100, k));
  padded.StartEpisode(0, s0);
  padded.Add(0, {s0, act, 0.0, s1, 1.0, true});
  padded.Add(0, {s1, act, 0.0, s1, 1.0, false});
  const TransitionBatch p = padded.Sample(4, rng);
  for (int64_t i = 0; i < p.size(); ++i) {
    const bool first_step = p.observations.at(i, 1) == 0.0f;
    EXPECT_EQ(p.firsts[i], first_step ? 1.0f : 0.0f);
    // the window of step 1 is [padding token 1, step 0]; of step 0, the two padding tokens
    EXPECT_EQ(p.window_firsts[i * 2], first_step ? 1.0f : 0.0f);
    EXPECT_EQ(p.window_firsts[i * 2 + 1], first_step ? 0.0f : 1.0f);
  }
}

TEST(ReplayBufferTest, SamplesAreStratifiedOverContexts) {
  const int contexts = 5, per_context = 12;
  MultiContextReplayBuffer buffer(Options(contexts, 1000, 0));
  Filler fill{buffer};
  // unequal amounts of data per context must not change the 12-per-context split
  for (int c = 0; c < contexts; ++c) {
    for (int e = 0; e <= c; ++e) fill.Episode(c, e, 10);
  }
  Rng rng(5);
  TransitionBatch b = buffer.Sample(per_context, rng);
  ASSERT_EQ(b.size(), contexts * per_context);
  EXPECT_FALSE(b.window_observations.defined());
  EXPECT_FALSE(b.contexts.defined());
  for (int64_t row = 0; row < b.size(); ++row) {
    const int c = static_cast<int>(row / per_context);
    EXPECT_EQ(b.context_indices[row], c);
    EXPECT_EQ(b.observations.at(row, 0), float(c));
    EXPECT_EQ(b.next_observations.at(row, 0), float(c));
  }
}

TEST(ReplayBufferTest, EveryRowCarriesTheTrueContextOfItsRing) {
  ReplayBufferOptions options = Options(3, 100, 0);
  options.contexts = {{0.5, -1.0}, {1.0, 1.0}, {1.5, -1.0}};
  MultiContextReplayBuffer buffer(options);
  Filler fill{buffer};
  for (int c = 0; c < 3; ++c) fill.Episode(c, 0, 5);
  Rng rng(2);
  const TransitionBatch b = buffer.Sample(4, rng);
  ASSERT_EQ(b.contexts.shape(), tensor::Shape({12, 2}));
  for (int64_t row = 0; row < b.size(); ++row) {
    const std::vector<double>& truth = options.contexts[b.context_indices[row]];
    EXPECT_EQ(b.contexts.at(row, 0), static_cast<float>(truth[0])) << row;
    EXPECT_EQ(b.contexts.at(row, 1), static_cast<float>(truth[1])) << row;
  }
}

TEST(ReplayBufferTest, StoresRewardAndDiscount) {
  MultiContextReplayBuffer buffer(Options(1, 100, 0));
  Filler fill{buffer};
  fill.Episode(0, 0, 4, /*terminal_discount=*/0.0);
  Rng rng(2);
  TransitionBatch b = buffer.Sample(64, rng);
  std::set<int> steps;
  for (int64_t row = 0; row < b.size(); ++row) {
    const int t = static_cast<int>(b.observations.at(row, 1));
    steps.insert(t);
    EXPECT_EQ(b.rewards.at(row, 0), float(t));
    EXPECT_EQ(b.discounts.at(row, 0), t == 3 ? 0.0f : 1.0f);
    EXPECT_EQ(b.next_observations.at(row, 1), float(t + 1));
  }
  EXPECT_EQ(steps, (std::set<int>{0, 1, 2, 3}));
}

TEST(ReplayBufferTest, RingWrapDropsTransitionsWhoseWindowWasOverwritten) {
  // capacity 10, K = 2, episodes of 4 transitions = 6 slots each. After three episodes
  // (18 slots) slots 8..17 remain: episode 1 is slots 6..11 (prefix 6, 7), so its steps 0 and
  // 1 lost (part of) their windows; steps 2, 3 and all of episode 2 remain.
  MultiContextReplayBuffer buffer(Options(1, 10, 2));
  Filler fill{buffer};
  for (int e = 0; e < 3; ++e) fill.Episode(0, e, 4);
  EXPECT_EQ(buffer.NumSampleable(0), 6);
  Rng rng(9);
  std::set<int> seen;
  for (int draw = 0; draw < 20; ++draw) {
    TransitionBatch b = buffer.Sample(16, rng);
    for (int64_t row = 0; row < b.size(); ++row) {
      seen.insert(static_cast<int>(b.observations.at(row, 1)));
      // the window still holds the previous steps of the same episode
      const int t = static_cast<int>(b.observations.at(row, 1)) % 100;
      const int episode = static_cast<int>(b.observations.at(row, 1)) / 100;
      const float last = b.window_observations.data()[(row * 2 + 1) * 2 + 1];
      EXPECT_EQ(last, t >= 1 ? 100.0f * episode + t - 1 : 100.0f * episode);
    }
  }
  EXPECT_EQ(seen, (std::set<int>{102, 103, 200, 201, 202, 203}));
}

TEST(ReplayBufferTest, RingWrapKeepsOnlyTheNewestTransitionsWithoutWindow) {
  MultiContextReplayBuffer buffer(Options(1, 8, 0));
  Filler fill{buffer};
  fill.Episode(0, 0, 5);
  fill.Episode(0, 1, 5);  // 10 transitions into 8 slots: steps 0, 1 of episode 0 are gone
  EXPECT_EQ(buffer.NumSampleable(0), 8);
  Rng rng(4);
  std::set<int> seen;
  TransitionBatch b = buffer.Sample(400, rng);
  for (int64_t row = 0; row < b.size(); ++row) seen.insert(int(b.observations.at(row, 1)));
  EXPECT_EQ(seen, (std::set<int>{2, 3, 4, 100, 101, 102, 103, 104}));
}

TEST(ReplayBufferTest, SameSeedGivesSameBatches) {
  MultiContextReplayBuffer buffer(Options(3, 500, 4));
  Filler fill{buffer};
  for (int c = 0; c < 3; ++c) {
    for (int e = 0; e < 5; ++e) fill.Episode(c, e, 20);
  }
  Rng a(11), b(11), other(12);
  for (int i = 0; i < 3; ++i) {
    TransitionBatch x = buffer.Sample(12, a), y = buffer.Sample(12, b);
    EXPECT_EQ(x.observations.ToVector(), y.observations.ToVector());
    EXPECT_EQ(x.window_actions.ToVector(), y.window_actions.ToVector());
  }
  Rng a2(11);
  EXPECT_NE(buffer.Sample(12, a2).observations.ToVector(),
            buffer.Sample(12, other).observations.ToVector());
}

// The whole batch as one vector, for exact comparison.
std::vector<float> Flatten(const TransitionBatch& b) {
  std::vector<float> out;
  for (const tensor::Tensor* t : {&b.observations, &b.actions, &b.rewards, &b.next_observations,
                                  &b.discounts, &b.window_observations, &b.window_actions,
                                  &b.window_firsts}) {
    const std::vector<float> v = t->ToVector();
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

TEST(ReplayBufferTest, ARestoredBufferSamplesAndGrowsAsTheOriginal) {
  // wrapped rings (capacity 30 < 5 episodes of 8 slots) and one ring mid-episode
  MultiContextReplayBuffer original(Options(3, 30, 2)), restored(Options(3, 30, 2));
  Filler fill{original};
  for (int c = 0; c < 3; ++c) {
    for (int e = 0; e < 5; ++e) fill.Episode(c, e, 6);
  }
  original.StartEpisode(1, std::vector<double>{1.0, 500.0});
  original.Add(1, {std::vector<double>{1.0, 500.0}, std::vector<double>{1.0}, 0.0,
                   std::vector<double>{1.0, 501.0}, 1.0});
  ReplayBufferState state;
  original.SaveState(&state);
  ASSERT_TRUE(restored.RestoreState(state).ok());
  for (int c = 0; c < 3; ++c) EXPECT_EQ(restored.NumSampleable(c), original.NumSampleable(c));
  Rng a(5), b(5);
  EXPECT_EQ(Flatten(restored.Sample(9, b)), Flatten(original.Sample(9, a)));
  // and both go on alike
  Filler fill_restored{restored};
  fill.Episode(2, 9, 6);
  fill_restored.Episode(2, 9, 6);
  EXPECT_EQ(Flatten(restored.Sample(9, b)), Flatten(original.Sample(9, a)));
}

TEST(ReplayBufferTest, RestoreRefusesAStateOfOtherOptionsAndChangesNothing) {
  MultiContextReplayBuffer small(Options(2, 30, 0)), other(Options(2, 30, 0));
  Filler fill{small};
  fill.Episode(0, 0, 5);
  fill.Episode(1, 0, 5);
  ReplayBufferState state;
  small.SaveState(&state);
  MultiContextReplayBuffer three(Options(3, 30, 0));
  EXPECT_NE(three.RestoreState(state).message().find("2 rings"), std::string::npos);
  state.mutable_rings(1)->mutable_rewards()->resize(3);
  const absl::Status status = other.RestoreState(state);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("ring 1"), std::string::npos) << status;
  EXPECT_FALSE(other.CanSample());
}

TEST(ReplayBufferTest, CannotSampleUntilEveryContextHasData) {
  MultiContextReplayBuffer buffer(Options(2, 100, 0));
  Filler fill{buffer};
  EXPECT_FALSE(buffer.CanSample());
  fill.Episode(0, 0, 3);
  EXPECT_FALSE(buffer.CanSample());
  fill.Episode(1, 0, 3);
  EXPECT_TRUE(buffer.CanSample());
}

}  // namespace
}  // namespace ctxrl::rl
