#include "rl/trainer.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/file_lock.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/sac.h"
#include "rl/sac_config.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A tiny schedule: 2 training contexts of DI, 10 random steps, 20 training steps.
TrainerOptions TinyOptions() {
  TrainerOptions options;
  options.env = "di";
  options.sac.add_hidden_sizes(16);
  options.schedule.set_num_train_envs(2);
  options.schedule.set_learning_starts(10);
  options.schedule.set_total_steps(20);
  options.evaluation.set_every(10);
  options.evaluation.set_episodes(1);
  options.schedule.set_batch_per_context(4);
  options.seed = 3;
  options.show_progress = false;
  return options;
}

TEST(TrainerTest, RunsTheScheduleAndEvaluatesAllThreeSets) {
  ASSERT_OK_AND_ASSIGN(results::RunResult result, Train(TinyOptions()));
  EXPECT_TRUE(result.complete());
  EXPECT_EQ(result.env(), "di");
  EXPECT_EQ(result.method(), "DR");
  EXPECT_EQ(result.seed(), 3);
  ASSERT_EQ(result.evaluations_size(), 3);
  const int64_t steps[] = {0, 10, 20};
  for (int e = 0; e < 3; ++e) {
    const results::Evaluation& evaluation = result.evaluations(e);
    EXPECT_EQ(evaluation.step(), steps[e]);
    ASSERT_EQ(evaluation.sets_size(), 3);
    EXPECT_EQ(evaluation.sets(0).set(), results::CONTEXT_SET_TRAIN);
    EXPECT_EQ(evaluation.sets(1).set(), results::CONTEXT_SET_EVAL_IN);
    EXPECT_EQ(evaluation.sets(2).set(), results::CONTEXT_SET_EVAL_OUT);
    for (const results::SetEvaluation& set : evaluation.sets()) {
      ASSERT_EQ(set.contexts_size(), 20);  // every set is evaluated on all its 20 contexts
      for (const results::ContextReturns& context : set.contexts()) {
        ASSERT_EQ(context.episode_returns_size(), 1);
        EXPECT_GE(context.episode_returns(0), 0.0);
        EXPECT_LE(context.episode_returns(0), 100.0);  // DI: at most 1 per step, 100 steps
        EXPECT_EQ(context.values_size(), 2);           // mass, action_factor
      }
    }
  }
  EXPECT_THAT(result.config_text(), HasSubstr("total_steps: 20"));
  EXPECT_THAT(ResultTable(result), HasSubstr("score"));
}

TEST(TrainerTest, DiagnosticsGoIntoTheResultAndTheCsvEveryNUpdates) {
  TrainerOptions options = TinyOptions();
  options.execution.set_diagnostics_every(5);
  options.diagnostics_path = std::string(std::getenv("TEST_TMPDIR")) + "/diagnostics.csv";
  ASSERT_OK_AND_ASSIGN(results::RunResult result, Train(options));
  const results::TrainingDiagnostics& diagnostics = result.diagnostics();
  EXPECT_THAT(diagnostics.updates(), ::testing::ElementsAre(5, 10, 15, 20));
  ASSERT_GE(diagnostics.names_size(), 2);
  EXPECT_EQ(diagnostics.names(0), "critic_loss");
  EXPECT_EQ(diagnostics.values_size(), 4 * diagnostics.names_size());
  ASSERT_OK_AND_ASSIGN(std::string csv, ReadFile(options.diagnostics_path));
  const std::vector<std::string> lines = absl::StrSplit(csv, '\n', absl::SkipEmpty());
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_TRUE(absl::StartsWith(lines[0], "update,vector_step,wall_seconds,")) << lines[0];
  EXPECT_TRUE(absl::StartsWith(lines[4], "20,30,")) << lines[4];  // 10 random steps first
  // none without diagnostics_every
  options.execution.set_diagnostics_every(0);
  ASSERT_OK_AND_ASSIGN(results::RunResult without, Train(options));
  EXPECT_FALSE(without.has_diagnostics());
}

TEST(TrainerTest, SameSeedGivesTheSameRun) {
  ASSERT_OK_AND_ASSIGN(results::RunResult a, Train(TinyOptions()));
  ASSERT_OK_AND_ASSIGN(results::RunResult b, Train(TinyOptions()));
  a.clear_wall_time_seconds();
  b.clear_wall_time_seconds();
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
}

TEST(TrainerTest, UnknownEnvironmentIsNotFoundListingKnownNames) {
  TrainerOptions options = TinyOptions();
  options.env = "cartpol";
  EXPECT_THAT(Train(options).status(), StatusIs(absl::StatusCode::kNotFound, HasSubstr("cartpol")));
}

TEST(TrainerTest, ReplayBufferThatCannotBeAllocatedIsResourceExhaustedNamingTheField) {
  TrainerOptions options = TinyOptions();
  options.schedule.set_buffer_capacity(100'000'000'000'000);  // ~4 PB: beyond the address space
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kResourceExhausted,
                       HasSubstr("schedule.buffer_capacity = 100000000000000: the replay "
                                 "buffer needs")));
}

TEST(TrainerTest, InvalidConfigNamesTheField) {
  TrainerOptions options = TinyOptions();
  options.sac.set_tau(2.0);
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("SacConfig.tau = 2")));
  options = TinyOptions();
  options.schedule.set_buffer_capacity(100);  // 50 slots per context < two 100-step episodes
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("buffer_capacity")));
}

// A method whose own loss diverges at update `at`.
class DivergingMethod : public ContextMethod {
 public:
  explicit DivergingMethod(int at) : at_(at) {}
  std::string name() const override { return "diverging"; }
  ConditioningSpec spec() const override { return {}; }
  std::vector<tensor::Tensor> ConditioningInputs(const TransitionBatch&, bool) override {
    return {};
  }
  absl::StatusOr<MethodUpdate> Update(const TransitionBatch&) override {
    return MethodUpdate{updates_++ == at_ ? std::nan("") : 0.0, {}};
  }
  Conditioning Condition(SacNetwork, absl::Span<const autodiff::Var>) const override {
    return {};
  }

 private:
  int at_, updates_ = 0;
};

TEST(TrainerTest, NanLossStopsTheRunNamingLossAndStepAndKeepsPartialResults) {
  TrainerOptions options = TinyOptions();
  options.make_method =
      [](const MethodEnvironment&) -> absl::StatusOr<std::unique_ptr<ContextMethod>> {
    return std::make_unique<DivergingMethod>(/*at=*/0);
  };
  results::RunResult partial;
  EXPECT_THAT(Train(options, &partial).status(),
              StatusIs(absl::StatusCode::kInternal,
                       HasSubstr("training step 0: context loss is nan at update 0")));
  EXPECT_FALSE(partial.complete());
  EXPECT_EQ(partial.evaluations_size(), 1);  // the step-0 evaluation
}

TEST(TrainerTest, NanLossKeepsTheCheckpointOfTheLastEvaluation) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/run.checkpoint";
  TrainerOptions options = TinyOptions();
  options.checkpoint_path = path;
  // evaluations at steps 0 and 10, NaN at step 15
  options.make_method =
      [](const MethodEnvironment&) -> absl::StatusOr<std::unique_ptr<ContextMethod>> {
    return std::make_unique<DivergingMethod>(/*at=*/15);
  };
  results::RunResult partial;
  EXPECT_THAT(Train(options, &partial).status(),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("training step 15")));
  EXPECT_EQ(partial.evaluations_size(), 2);

  // the checkpoint holds the learner after 10 updates: it loads, and it is trained
  SacDimensions dims;
  dims.observation_dim = 4;  // DI: 2-D position and velocity; 2-D force in [-1, 1]
  dims.action_dim = 2;
  dims.action_minimum = {-1.0, -1.0};
  dims.action_maximum = {1.0, 1.0};
  SacLearner fresh(options.sac, dims, nullptr, options.seed);
  SacLearner restored(options.sac, dims, nullptr, options.seed);
  ASSERT_OK(restored.LoadCheckpoint(path));
  const auto& fresh_entries = fresh.actor_parameters().entries();
  const auto& restored_entries = restored.actor_parameters().entries();
  bool trained = false;
  for (size_t i = 0; i < fresh_entries.size(); ++i) {
    trained = trained || fresh_entries[i].var.value().ToVector() !=
                             restored_entries[i].var.value().ToVector();
  }
  EXPECT_TRUE(trained);
}

TEST(TrainerTest, UnwritableCheckpointStopsTheRunNamingThePath) {
  // the checkpoint's directory would have to be made where a file stands
  const std::string blocker = ::testing::TempDir() + "/checkpoint_blocker";
  { std::ofstream(blocker) << "a file"; }
  TrainerOptions options = TinyOptions();
  options.checkpoint_path = blocker + "/run.checkpoint";
  const absl::Status status = Train(options).status();
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr(blocker));
}

// Window 3, no features: checks what the policy would see when acting. Mid-episode, the last
// window token must be the transition that led to the current observation; the only other
// case is an episode's first step, whose window is the warm-up rollout (or padding).
struct WindowCounts {
  int first_steps = 0, warm_up_windows = 0;
};
class WindowCheckingMethod : public ContextMethod {
 public:
  explicit WindowCheckingMethod(WindowCounts* counts) : counts_(counts) {}
  std::string name() const override { return "window_check"; }
  ConditioningSpec spec() const override {
    ConditioningSpec spec;
    spec.window = 3;
    return spec;
  }
  std::vector<tensor::Tensor> ConditioningInputs(const TransitionBatch& batch, bool) override {
    const int64_t k = 3, o = batch.observations.dim(1), a = batch.window_actions.dim(2);
    EXPECT_EQ(batch.window_observations.dim(1), k);
    for (int64_t i = 0; i < batch.size(); ++i) {
      bool chained = true, padding = true;
      for (int64_t j = 0; j < o; ++j) {
        const float next = batch.window_next_observations[(i * k + k - 1) * o + j];
        chained = chained && next == batch.observations.at(i, j);
      }
      for (int64_t t = 0; t < k * a; ++t)
        padding = padding && batch.window_actions[i * k * a + t] == 0;
      if (!chained) {
        ++counts_->first_steps;
        counts_->warm_up_windows += !padding;
        // the window's oldest token began with a reset (the warm-up's, or padding)
        EXPECT_EQ(batch.window_firsts[i * k], 1.0f);
      }
    }
    return {};
  }
  // replay batches are the buffer's tests, not this one's
  absl::StatusOr<MethodUpdate> Update(const TransitionBatch&) override { return MethodUpdate(); }
  Conditioning Condition(SacNetwork, absl::Span<const autodiff::Var>) const override {
    return {};
  }

 private:
  WindowCounts* counts_;
};

MethodFactory WindowChecking(WindowCounts* counts) {
  return [counts](const MethodEnvironment&) -> absl::StatusOr<std::unique_ptr<ContextMethod>> {
    return std::make_unique<WindowCheckingMethod>(counts);
  };
}

// Records the true contexts the method is given: when acting (by `training`, i.e. collecting
// or evaluating) and in replay batches (with each row's ring).
struct SeenContexts {
  std::set<std::vector<float>> acting_training, acting_evaluation;
  std::map<int, std::set<std::vector<float>>> replay_by_ring;
};
class ContextRecordingMethod : public ContextMethod {
 public:
  explicit ContextRecordingMethod(SeenContexts* seen) : seen_(seen) {}
  std::string name() const override { return "context_recording"; }
  ConditioningSpec spec() const override { return {}; }
  std::vector<tensor::Tensor> ConditioningInputs(const TransitionBatch& batch,
                                                 bool training) override {
    for (int64_t i = 0; i < batch.size(); ++i) {
      (training ? seen_->acting_training : seen_->acting_evaluation).insert(Row(batch, i));
    }
    return {};
  }
  absl::StatusOr<MethodUpdate> Update(const TransitionBatch& batch) override {
    for (int64_t i = 0; i < batch.size(); ++i) {
      seen_->replay_by_ring[batch.context_indices[i]].insert(Row(batch, i));
    }
    return MethodUpdate();
  }
  Conditioning Condition(SacNetwork, absl::Span<const autodiff::Var>) const override {
    return {};
  }

 private:
  static std::vector<float> Row(const TransitionBatch& batch, int64_t i) {
    EXPECT_EQ(batch.contexts.shape(), tensor::Shape({batch.size(), 2}));
    return {batch.contexts.at(i, 0), batch.contexts.at(i, 1)};
  }
  SeenContexts* seen_;
};

TEST(TrainerTest, EveryActingAndReplayedRowCarriesItsTrueContext) {
  TrainerOptions options = TinyOptions();  // DI: (mass, action_factor); 2 training contexts
  SeenContexts seen;
  options.make_method = [&seen](const MethodEnvironment& environment)
      -> absl::StatusOr<std::unique_ptr<ContextMethod>> {
    EXPECT_EQ(environment.context.size(), 2u);
    EXPECT_EQ(environment.context[0].name, "mass");
    return std::make_unique<ContextRecordingMethod>(&seen);
  };
  ASSERT_OK_AND_ASSIGN(results::RunResult result, Train(options));
  // the contexts of each set as the result records them
  std::map<results::ContextSet, std::set<std::vector<float>>> by_set;
  for (const results::SetEvaluation& set : result.evaluations(0).sets()) {
    for (const results::ContextReturns& context : set.contexts()) {
      std::vector<float> row(2);
      for (const results::ContextValue& v : context.values()) {
        row[v.name() == "mass" ? 0 : 1] = static_cast<float>(v.value());
      }
      by_set[set.set()].insert(row);
    }
  }
  // evaluation acts on all three sets with their own contexts (not training ones by index)
  std::set<std::vector<float>> all_sets;
  for (const auto& [set, rows] : by_set) all_sets.insert(rows.begin(), rows.end());
  EXPECT_EQ(seen.acting_evaluation, all_sets);
  EXPECT_EQ(by_set[results::CONTEXT_SET_EVAL_OUT].size(), 20u);
  // collecting acts on the 2 training contexts; each replay ring holds exactly one of them
  EXPECT_EQ(seen.acting_training.size(), 2u);
  ASSERT_EQ(seen.replay_by_ring.size(), 2u);
  std::set<std::vector<float>> replayed;
  for (const auto& [ring, rows] : seen.replay_by_ring) {
    EXPECT_EQ(rows.size(), 1u) << "ring " << ring;
    replayed.insert(rows.begin(), rows.end());
  }
  EXPECT_EQ(replayed, seen.acting_training);
}

TEST(TrainerTest, StoredDiscountBootstrapsTruncationUnlessThePresetSaysTerminal) {
  EXPECT_EQ(StoredDiscount(1.0, /*truncated=*/true, /*terminal_on_truncation=*/false), 1.0);
  EXPECT_EQ(StoredDiscount(1.0, true, true), 0.0);
  EXPECT_EQ(StoredDiscount(0.0, false, false), 0.0);  // a true terminal state
  EXPECT_EQ(StoredDiscount(1.0, false, true), 1.0);   // mid-episode
}

// How the evaluation runs its episodes (rl/evaluator_test.cc checks that they are the same
// episodes) does not touch training.
TEST(TrainerTest, EvaluationSideBySideLeavesTrainingUntouched) {
  const auto run = [](int side_by_side, bool with_window) {
    TrainerOptions options = TinyOptions();
    options.env = "ode";
    options.evaluation.set_episodes(5);
    options.evaluation.set_side_by_side(side_by_side);
    WindowCounts counts;
    if (with_window) options.make_method = WindowChecking(&counts);
    absl::StatusOr<results::RunResult> result = Train(options);
    EXPECT_OK(result.status());
    return result.value_or(results::RunResult());
  };
  for (const bool with_window : {false, true}) {
    const results::RunResult one = run(1, with_window);
    ASSERT_EQ(one.evaluations_size(), 3);
    for (const int side_by_side : {2, 5}) {
      const results::RunResult batched = run(side_by_side, with_window);
      EXPECT_EQ(batched.learning_curve_size(), one.learning_curve_size());
      for (int c = 0; c < one.learning_curve_size(); ++c) {
        EXPECT_EQ(batched.learning_curve(c).mean_episode_return(),
                  one.learning_curve(c).mean_episode_return())
            << "side by side " << side_by_side << (with_window ? ", window" : "");
      }
      ASSERT_EQ(batched.evaluations_size(), 3);
    }
  }
}

TEST(TrainerTest, FixedTrainingContextsAreUsedForTrainingAndTheTrainEvaluation) {
  TrainerOptions options = TinyOptions();
  envs::Context context;
  context.values = {{"mass", 1.0}, {"action_factor", 1.0}};
  options.train_contexts = {context};
  options.evaluate_eval_sets = false;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, Train(options));
  ASSERT_EQ(result.evaluations(0).sets_size(), 1);
  ASSERT_EQ(result.evaluations(0).sets(0).contexts_size(), 1);
  EXPECT_EQ(result.evaluations(0).sets(0).contexts(0).values(0).value(), 1.0);
}

// Resuming. ODE (dense rewards: every return tells of the policy), with evaluations every 60
// steps after 30 random ones, so that they fall in the middle of its 200-step episodes, some
// after an episode boundary. A run is compared by its result and by the agent it ends with
// (the checkpoint of its last evaluation, which any difference in any update would change).
TrainerOptions ResumableOptions(const std::string& name) {
  TrainerOptions options = TinyOptions();
  options.env = "ode";
  options.schedule.set_learning_starts(30);
  options.schedule.set_total_steps(250);
  options.evaluation.set_every(60);
  const std::string dir = ::testing::TempDir() + "/" + name;
  options.state_path = dir + "/run.state";
  options.checkpoint_path = dir + "/run.checkpoint";
  return options;
}

// The result without wall time, and the final agent's bytes.
std::string Outcome(const results::RunResult& result, const std::string& checkpoint_path) {
  results::RunResult copy = result;
  copy.clear_wall_time_seconds();
  absl::StatusOr<std::string> agent = ReadFile(checkpoint_path);
  EXPECT_OK(agent.status());
  return copy.SerializeAsString() + agent.value_or("");
}

std::string Uninterrupted(TrainerOptions options) {
  options.state_path.clear();
  options.checkpoint_path += ".uninterrupted";
  absl::StatusOr<results::RunResult> result = Train(options);
  EXPECT_OK(result.status());
  return result.ok() ? Outcome(*result, options.checkpoint_path) : "";
}

std::string Resumed(const TrainerOptions& options) {
  absl::StatusOr<results::RunResult> result = Train(options);
  EXPECT_OK(result.status());
  if (!result.ok()) return "";
  EXPECT_TRUE(result->complete());
  return Outcome(*result, options.checkpoint_path);
}

void Pause(TrainerOptions options, int64_t step) {
  options.pause_at_step = step;
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kCancelled, HasSubstr("paused at training step")));
}

TEST(TrainerTest, APausedAndResumedRunGivesTheUninterruptedResultBitForBit) {
  for (const bool with_window : {false, true}) {
    TrainerOptions options = ResumableOptions(with_window ? "window" : "plain");
    WindowCounts counts;
    if (with_window) options.make_method = WindowChecking(&counts);
    const std::string expected = Uninterrupted(options);
    for (const int64_t step : {0, 60, 180}) {
      Pause(options, step);
      EXPECT_TRUE(Resumed(options) == expected)
          << "resumed at step " << step << (with_window ? ", with a window" : "");
      ASSERT_OK(RemoveRunState(options.state_path));
    }
  }
}

TEST(TrainerTest, ARunResumesUnderOtherExecutionFieldsWithTheUninterruptedResult) {
  TrainerOptions options = ResumableOptions("execution");
  const std::string expected = Uninterrupted(options);
  Pause(options, 120);
  options.execution.set_gemm_threads(2);
  options.execution.set_env_threads(2);
  options.execution.set_compiled_updates(false);
  EXPECT_TRUE(Resumed(options) == expected);
}

// rl/run_state_store_test.cc tests the store itself (rotation, damaged states, keys, the lock);
// the two below check that Train keys its state by its run and holds the lock.
TEST(TrainerTest, AStateOfAnotherRunIsRefused) {
  TrainerOptions options = ResumableOptions("another");
  Pause(options, 60);
  options.seed = 4;
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       AllOf(HasSubstr("holds the state of another run (ode / DR / seed 3"),
                             HasSubstr(options.state_path))));
  options.seed = 3;
  options.schedule.set_batch_per_context(5);
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("another config")));
}

TEST(TrainerTest, ASecondProcessOnTheSameRunIsRefused) {
  TrainerOptions options = ResumableOptions("locked");
  ASSERT_OK(MakeDirectories(::testing::TempDir() + "/locked"));
  ASSERT_OK_AND_ASSIGN(FileLock held, FileLock::Acquire(options.state_path + ".lock", "test"));
  EXPECT_THAT(Train(options).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("is in use")));
}

}  // namespace
}  // namespace ctxrl::rl
