#include "rl/acting_env.h"

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/vector_env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

// First steps (the last window token does not lead to the current observation) and, of those,
// windows that are a warm-up rollout rather than padding.
struct WindowCounts {
  int first_steps = 0, warm_up_windows = 0;
};

// For DI (2-D actions): acts 0.25 in every dimension. With window 3, checks what it would
// see when acting. Mid-episode, the last window token must be the transition that led to the
// current observation; the only other case is an episode's first step, whose window is the
// warm-up rollout (or padding).
class WindowCheckingAgent : public Agent {
 public:
  explicit WindowCheckingAgent(WindowCounts* counts, int window = 3)
      : counts_(counts), window_(window) {}
  std::string name() const override { return "window_check"; }
  int window() const override { return window_; }
  absl::Status Update(const TransitionBatch&) override { return absl::OkStatus(); }
  tensor::Tensor Act(const TransitionBatch& batch, bool) override {
    if (window_ == 3) CheckWindows(batch);
    return tensor::Tensor::Full({batch.size(), 2}, 0.25f);
  }
  absl::StatusOr<std::string> SaveState() const override { return std::string(); }
  absl::Status LoadState(absl::string_view, absl::string_view) override { return absl::OkStatus(); }

 private:
  void CheckWindows(const TransitionBatch& batch) {
    const int64_t k = 3, o = batch.observations.dim(1), a = batch.window_actions.dim(2);
    EXPECT_EQ(batch.window_observations.dim(1), k);
    for (int64_t i = 0; i < batch.size(); ++i) {
      bool chained = true, padding = true;
      for (int64_t j = 0; j < o; ++j) {
        const float next = batch.window_next_observations[(i * k + k - 1) * o + j];
        chained = chained && next == batch.observations.at(i, j);
      }
      for (int64_t t = 0; t < k * a; ++t) {
        padding = padding && batch.window_actions[i * k * a + t] == 0;
      }
      if (!chained) {
        ++counts_->first_steps;
        counts_->warm_up_windows += !padding;
        // the window's oldest token began with a reset (the warm-up's, or padding)
        EXPECT_EQ(batch.window_firsts[i * k], 1.0f);
      }
    }
  }

  WindowCounts* counts_;
  int window_;
};

// DI's first two training contexts, with the context vectors.
ActingEnv MakeDiActingEnv(int window, bool with_contexts = true) {
  absl::StatusOr<std::vector<envs::Context>> all =
      envs::MakeContextSet("di", envs::ContextSetKind::kTrain);
  EXPECT_OK(all.status());
  std::vector<envs::Context> contexts = {(*all)[0], (*all)[19]};
  absl::StatusOr<std::unique_ptr<envs::VectorEnv>> env =
      envs::VectorEnv::Create("di", contexts, /*run_seed=*/5, /*set_stream=*/0, {});
  EXPECT_OK(env.status());
  absl::StatusOr<std::vector<envs::ContextRange>> ranges = envs::ContextRanges("di");
  EXPECT_OK(ranges.status());
  return MakeActingEnv(*std::move(env), window,
                       with_contexts ? *ranges : std::vector<envs::ContextRange>());
}

EpisodeReset ResetOf(ActingEnv& acting) {
  return [&acting](int) { return acting.env->Reset(); };
}

TEST(ActingEnvTest, CarriesEachInstancesTrueContext) {
  ActingEnv acting = MakeDiActingEnv(/*window=*/0);
  ASSERT_EQ(acting.contexts.shape(), tensor::Shape({2, 2}));
  ASSERT_OK_AND_ASSIGN(std::vector<envs::ContextRange> ranges, envs::ContextRanges("di"));
  for (int i = 0; i < 2; ++i) {
    const std::vector<double> expected = envs::ContextVector(ranges, acting.env->contexts()[i]);
    EXPECT_EQ(acting.contexts.at(i, 0), static_cast<float>(expected[0]));
    EXPECT_EQ(acting.contexts.at(i, 1), static_cast<float>(expected[1]));
  }
  EXPECT_NE(acting.contexts.at(0, 0), acting.contexts.at(1, 0));
  EXPECT_FALSE(MakeDiActingEnv(0, /*with_contexts=*/false).contexts.defined());
}

TEST(ActingEnvTest, ActingInputsAreTheObservationsOneRowPerInstance) {
  ActingEnv acting = MakeDiActingEnv(/*window=*/2);
  WindowCounts counts;
  WindowCheckingAgent agent(&counts, /*window=*/2);
  ActingLoop loop(&agent, nullptr, /*context_warm_up=*/false);
  ASSERT_OK(loop.BeginEpisodes(acting, ActMode::kStochastic, ResetOf(acting)));
  const TransitionBatch inputs = ActingInputs(acting);
  ASSERT_EQ(inputs.size(), 2);
  EXPECT_THAT(inputs.context_indices, ::testing::ElementsAre(0, 1));
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 4; ++j) {
      EXPECT_EQ(inputs.observations.at(i, j),
                static_cast<float>(acting.env->timestep().observation(i)[j]));
    }
  }
  EXPECT_EQ(inputs.window_observations.dim(1), 2);
  EXPECT_EQ(inputs.contexts.shape(), tensor::Shape({2, 2}));
}

TEST(ActingEnvTest, ActingWindowsAreThePreviousTransitionsOrTheWarmUp) {
  for (const bool warm_up : {true, false}) {
    ActingEnv acting = MakeDiActingEnv(/*window=*/3);
    WindowCounts counts;
    WindowCheckingAgent agent(&counts);
    ActingLoop loop(&agent, nullptr, warm_up);
    // two episodes of both instances
    for (int episode = 0; episode < 2; ++episode) {
      ASSERT_OK(loop.BeginEpisodes(acting, ActMode::kStochastic, ResetOf(acting)));
      while (!acting.env->timestep().last()) {
        ASSERT_OK(loop.Step(acting, ActMode::kStochastic, nullptr));
      }
    }
    if (warm_up) {
      // each episode's first step, in each instance, has its warm-up as the window
      EXPECT_EQ(counts.first_steps, 2 * 2);
      EXPECT_EQ(counts.warm_up_windows, 2 * 2);
    } else {
      EXPECT_EQ(counts.first_steps, 0);  // padding ends with the first observation itself
    }
  }
}

TEST(ActingEnvTest, StepHandsEveryInstancesTransitionToTheSinkFirstOnlyAfterAReset) {
  ActingEnv acting = MakeDiActingEnv(/*window=*/0);
  WindowCounts counts;
  WindowCheckingAgent agent(&counts, /*window=*/0);
  ActingLoop loop(&agent, nullptr, /*context_warm_up=*/true);
  ASSERT_OK(loop.BeginEpisodes(acting, ActMode::kStochastic, ResetOf(acting)));
  std::vector<std::vector<double>> previous(2);
  for (int i = 0; i < 2; ++i) {
    const absl::Span<const double> first = acting.env->timestep().observation(i);
    previous[i].assign(first.begin(), first.end());
  }
  int transitions = 0, firsts = 0, truncated_ones = 0;
  for (int t = 0; !acting.env->timestep().last(); ++t) {
    ASSERT_OK(loop.Step(
        acting, ActMode::kStochastic, [&](int i, const TransitionView& transition, bool truncated) {
          ++transitions;
          firsts += transition.first;
          EXPECT_EQ(transition.first, t == 0);
          truncated_ones += truncated;
          // the observation the step began in, and the action taken
          EXPECT_THAT(transition.observation, ::testing::ElementsAreArray(previous[i]));
          EXPECT_THAT(transition.action, ::testing::Each(0.25));
          previous[i].assign(transition.next_observation.begin(),
                             transition.next_observation.end());
        }));
  }
  EXPECT_EQ(transitions, 2 * 100);  // DI: 100-step episodes
  EXPECT_EQ(firsts, 2);
  EXPECT_EQ(truncated_ones, 2);  // the time limit ends them
  EXPECT_THAT(acting.at_start, ::testing::Each(0));
}

TEST(ActingEnvTest, RandomActionsAreUniformWithinTheBoundsFromTheLoopsStream) {
  ActingEnv acting = MakeDiActingEnv(/*window=*/0);
  WindowCounts counts;
  WindowCheckingAgent agent(&counts, /*window=*/0);
  Rng stream(7, 3), same(7, 3);
  ActingLoop loop(&agent, &stream, /*context_warm_up=*/false);
  ASSERT_OK(loop.BeginEpisodes(acting, ActMode::kRandom, ResetOf(acting)));
  const std::vector<double> actions = loop.Actions(acting, ActMode::kRandom);
  ASSERT_EQ(actions.size(), 2u * 2u);  // [num_envs * action_dim]
  for (size_t k = 0; k < actions.size(); ++k) {
    EXPECT_EQ(actions[k], same.Uniform(-1.0, 1.0));  // DI: forces in [-1, 1]
  }
  // the agent's policy otherwise
  EXPECT_THAT(loop.Actions(acting, ActMode::kDeterministic), ::testing::Each(0.25));
}

}  // namespace
}  // namespace ctxrl::rl
