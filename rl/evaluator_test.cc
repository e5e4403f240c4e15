#include "rl/evaluator.h"

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/registry.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

// Windows of an evaluation's acting inputs: first steps (the last window token does not lead
// to the current observation) and, of those, windows that are a warm-up rollout (not padding).
struct WindowCounts {
  int first_steps = 0, warm_up_windows = 0;
};

// Acts 0.5·tanh(first observation) in every action dimension, deterministically, and learns
// nothing. With `window` K > 0 it counts the windows it is given; with `representation` its z
// is each row's true context.
class FakeAgent : public Agent {
 public:
  FakeAgent(int action_dim, int window, bool representation, WindowCounts* counts = nullptr)
      : action_dim_(action_dim),
        window_(window),
        representation_(representation),
        counts_(counts) {}

  std::string name() const override { return "fake"; }
  int window() const override { return window_; }
  absl::Status Update(const TransitionBatch&) override { return absl::OkStatus(); }
  tensor::Tensor Act(const TransitionBatch& inputs, bool deterministic) override {
    EXPECT_TRUE(deterministic);
    if (counts_ != nullptr) CountWindows(inputs);
    tensor::Tensor actions = tensor::Tensor::Empty({inputs.size(), action_dim_});
    for (int64_t i = 0; i < inputs.size(); ++i) {
      for (int64_t d = 0; d < action_dim_; ++d) {
        actions[i * action_dim_ + d] = 0.5f * std::tanh(inputs.observations.at(i, 0));
      }
    }
    return actions;
  }
  tensor::Tensor Representation(const TransitionBatch& inputs) override {
    return representation_ ? inputs.contexts.Clone() : tensor::Tensor();
  }
  absl::StatusOr<std::string> SaveState() const override { return std::string(); }
  absl::Status LoadState(absl::string_view, absl::string_view) override { return absl::OkStatus(); }

 private:
  void CountWindows(const TransitionBatch& batch) {
    const int64_t k = window_, o = batch.observations.dim(1), a = batch.window_actions.dim(2);
    for (int64_t i = 0; i < batch.size(); ++i) {
      bool chained = true, padding = true;
      for (int64_t j = 0; j < o; ++j) {
        chained = chained && batch.window_next_observations[(i * k + k - 1) * o + j] ==
                                 batch.observations.at(i, j);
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

  int64_t action_dim_;
  int window_;
  bool representation_;
  WindowCounts* counts_;
};

int ActionDim(const std::string& env) {
  absl::StatusOr<std::unique_ptr<envs::Env>> made = envs::MakeEnv(env);
  EXPECT_OK(made.status());
  return made.ok() ? (*made)->spec().action.dim : 1;
}

// DI, one episode per context of each of the three sets.
EvaluatorOptions TinyOptions(const std::string& env = "di") {
  EvaluatorOptions options;
  options.env = env;
  options.evaluation.set_episodes(1);
  options.run_seed = 3;
  absl::StatusOr<std::vector<envs::ContextRange>> ranges = envs::ContextRanges(env);
  EXPECT_OK(ranges.status());
  options.context_ranges = ranges.value_or(std::vector<envs::ContextRange>());
  return options;
}

// The results of evaluating `agent` at steps 0, 10 and 20.
results::RunResult EvaluateThrice(const EvaluatorOptions& options, Agent& agent) {
  results::RunResult result;
  absl::StatusOr<std::unique_ptr<Evaluator>> evaluator = Evaluator::Create(options, &agent);
  EXPECT_OK(evaluator.status());
  if (!evaluator.ok()) return result;
  for (const int64_t step : {0, 10, 20}) EXPECT_OK((*evaluator)->Evaluate(step, result));
  return result;
}

TEST(EvaluatorTest, RecordsEveryEpisodeOfEveryContextOfTheThreeSets) {
  EvaluatorOptions options = TinyOptions();
  options.evaluation.set_episodes(2);
  FakeAgent agent(ActionDim("di"), /*window=*/0, /*representation=*/false);
  const results::RunResult result = EvaluateThrice(options, agent);
  ASSERT_EQ(result.evaluations_size(), 3);
  EXPECT_EQ(result.evaluations(2).step(), 20);
  for (const results::Evaluation& evaluation : result.evaluations()) {
    ASSERT_EQ(evaluation.sets_size(), 3);
    EXPECT_EQ(evaluation.sets(0).set(), results::CONTEXT_SET_TRAIN);
    EXPECT_EQ(evaluation.sets(1).set(), results::CONTEXT_SET_EVAL_IN);
    EXPECT_EQ(evaluation.sets(2).set(), results::CONTEXT_SET_EVAL_OUT);
    for (const results::SetEvaluation& set : evaluation.sets()) {
      ASSERT_EQ(set.contexts_size(), 20);
      for (int i = 0; i < set.contexts_size(); ++i) {
        const results::ContextReturns& context = set.contexts(i);
        EXPECT_EQ(context.context_index(), i);
        ASSERT_EQ(context.values_size(), 2);  // mass, action_factor
        EXPECT_EQ(context.values(0).name(), "mass");
        ASSERT_EQ(context.episode_returns_size(), 2);
        for (const double r : context.episode_returns()) {
          EXPECT_GE(r, 0.0);
          EXPECT_LE(r, 100.0);  // DI: at most 1 per step, 100 steps
        }
      }
    }
  }
  EXPECT_EQ(result.representations_size(), 0);  // no stride, and no z
}

TEST(EvaluatorTest, TheTrainSetIsTheGivenContextsAndTheEvalSetsCanBeLeftOut) {
  EvaluatorOptions options = TinyOptions();
  envs::Context context;
  context.values = {{"mass", 1.0}, {"action_factor", 1.0}};
  options.train_contexts = {context};
  options.evaluate_eval_sets = false;
  FakeAgent agent(ActionDim("di"), 0, false);
  const results::RunResult result = EvaluateThrice(options, agent);
  ASSERT_EQ(result.evaluations(0).sets_size(), 1);
  ASSERT_EQ(result.evaluations(0).sets(0).contexts_size(), 1);
  EXPECT_EQ(result.evaluations(0).sets(0).contexts(0).values(0).value(), 1.0);
}

TEST(EvaluatorTest, EveryEvaluationEpisodeStartsWithAWarmUpWindowOrPadding) {
  EvaluatorOptions options = TinyOptions();
  options.schedule.set_context_warm_up(true);
  WindowCounts counts;
  FakeAgent agent(ActionDim("di"), /*window=*/3, false, &counts);
  EvaluateThrice(options, agent);
  // 3 evaluations x 3 sets x 1 episode of 20 contexts
  EXPECT_EQ(counts.first_steps, 3 * 3 * 20);
  EXPECT_EQ(counts.warm_up_windows, 3 * 3 * 20);

  options.schedule.set_context_warm_up(false);
  WindowCounts padded;
  FakeAgent padded_agent(ActionDim("di"), 3, false, &padded);
  EvaluateThrice(options, padded_agent);
  EXPECT_EQ(padded.first_steps, 0);  // padding ends with the first observation itself
}

TEST(EvaluatorTest, RepresentationSamplesAreTakenInTheFirstEpisodeOfEverySetAndEvaluation) {
  EvaluatorOptions options = TinyOptions();  // 3 evaluations of 3 sets, 1 episode of 100 steps
  options.evaluation.set_representation_stride(25);
  FakeAgent agent(ActionDim("di"), 0, /*representation=*/true);
  const results::RunResult result = EvaluateThrice(options, agent);
  ASSERT_EQ(result.representations_size(), 3 * 3);
  for (const results::RepresentationSamples& samples : result.representations()) {
    EXPECT_EQ(samples.z_dim(), 2);
    EXPECT_EQ(samples.context_names_size(), 2);
    ASSERT_EQ(samples.context_index_size(), 4 * 20);  // steps 0, 25, 50, 75 of 20 contexts
    for (int i = 0; i < samples.context_index_size(); ++i) {
      EXPECT_EQ(samples.z(2 * i), static_cast<float>(samples.context_values(2 * i)));
      EXPECT_EQ(samples.z(2 * i + 1), static_cast<float>(samples.context_values(2 * i + 1)));
    }
  }
  EXPECT_EQ(result.representations(8).step(), 20);
  EXPECT_EQ(result.representations(8).set(), results::CONTEXT_SET_EVAL_OUT);
  // agents without a representation record none
  FakeAgent without(ActionDim("di"), 0, /*representation=*/false);
  EXPECT_EQ(EvaluateThrice(options, without).representations_size(), 0);
}

TEST(EvaluatorTest, EvaluationEpisodesSideBySideAreTheEpisodesRunOneAfterAnother) {
  // ODE: dense rewards, so the returns tell the episodes apart; 5 episodes, run one, two
  // (rounds of 2, 2 and 1) or all five at a time, with a window (warm-up resets) and without;
  // three evaluations, so that each continues the seeds of the one before
  const auto run = [](int side_by_side, bool with_window) {
    EvaluatorOptions options = TinyOptions("ode");
    options.evaluation.set_episodes(5);
    options.evaluation.set_side_by_side(side_by_side);
    options.schedule.set_context_warm_up(true);
    FakeAgent agent(ActionDim("ode"), with_window ? 3 : 0, false);
    return EvaluateThrice(options, agent);
  };
  for (const bool with_window : {false, true}) {
    const results::RunResult one = run(1, with_window);
    ASSERT_EQ(one.evaluations_size(), 3);
    std::set<double> distinct;
    for (const int side_by_side : {2, 5}) {
      const results::RunResult batched = run(side_by_side, with_window);
      ASSERT_EQ(batched.evaluations_size(), 3);
      for (int e = 0; e < 3; ++e) {
        for (int s = 0; s < 3; ++s) {
          const results::SetEvaluation& a = one.evaluations(e).sets(s);
          const results::SetEvaluation& b = batched.evaluations(e).sets(s);
          ASSERT_EQ(a.contexts_size(), b.contexts_size());
          for (int i = 0; i < a.contexts_size(); ++i) {
            ASSERT_EQ(b.contexts(i).episode_returns_size(), 5);
            for (int k = 0; k < 5; ++k) {
              const double expected = a.contexts(i).episode_returns(k);
              distinct.insert(expected);
              // equal up to rounding (docs/protocol.md, "Evaluation")
              EXPECT_NEAR(b.contexts(i).episode_returns(k), expected, 1e-6 * (1 + expected))
                  << "evaluation " << e << " set " << s << " context " << i << " episode " << k
                  << " side by side " << side_by_side << (with_window ? ", window" : "");
            }
          }
        }
      }
    }
    EXPECT_GT(distinct.size(), 20u);  // the episodes differ: each has its own seed
  }
}

TEST(EvaluatorTest, EpisodesStartedCountEveryResetOfEachSetsContexts) {
  EvaluatorOptions options = TinyOptions();
  options.evaluation.set_episodes(2);
  options.schedule.set_context_warm_up(true);
  FakeAgent agent(ActionDim("di"), /*window=*/3, false);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<Evaluator> evaluator, Evaluator::Create(options, &agent));
  EXPECT_THAT(*evaluator->mutable_episodes_started(), ::testing::ElementsAre(0, 0, 0));
  results::RunResult result;
  ASSERT_OK(evaluator->Evaluate(0, result));
  // 2 episodes, each reset twice (the warm-up's reset and the episode's)
  EXPECT_THAT(*evaluator->mutable_episodes_started(), ::testing::ElementsAre(4, 4, 4));
}

TEST(EvaluatorTest, EvaluationSeedIsDerivedFromTheRunSeed) {
  EXPECT_EQ(EvaluationSeed(3), EvaluationSeed(3));
  EXPECT_NE(EvaluationSeed(3), EvaluationSeed(4));
  EXPECT_NE(EvaluationSeed(3), 3u);
}

TEST(EvaluatorTest, ResultContextSetNamesEachKind) {
  EXPECT_EQ(ResultContextSet(envs::ContextSetKind::kTrain), results::CONTEXT_SET_TRAIN);
  EXPECT_EQ(ResultContextSet(envs::ContextSetKind::kEvalIn), results::CONTEXT_SET_EVAL_IN);
  EXPECT_EQ(ResultContextSet(envs::ContextSetKind::kEvalOut), results::CONTEXT_SET_EVAL_OUT);
}

TEST(EvaluatorTest, UnknownEnvironmentIsNotFound) {
  EvaluatorOptions options = TinyOptions();
  options.env = "cartpol";
  FakeAgent agent(ActionDim("di"), 0, false);
  EXPECT_THAT(Evaluator::Create(options, &agent).status(),
              testing::StatusIs(absl::StatusCode::kNotFound, ::testing::HasSubstr("cartpol")));
}

}  // namespace
}  // namespace ctxrl::rl
