#include "rl/run_state_store.h"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/file_io.h"
#include "base/file_lock.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/vector_env.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/acting_env.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "rl/run_state.pb.h"
#include "rl/trainer_config.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;

// A fresh directory for one test's run, and the state path in it.
std::string StatePath(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  EXPECT_OK(MakeDirectories(dir));
  return dir + "/run.state";
}

// The result of run `seed` of DR on ODE under the config of `schedule` and `execution`.
results::RunResult ResultOf(uint64_t seed, const ScheduleConfig& schedule = ScheduleConfig(),
                            const ExecutionConfig& execution = ExecutionConfig()) {
  results::RunResult result;
  result.set_env("ode");
  result.set_method("DR");
  result.set_seed(static_cast<int64_t>(seed));
  result.set_config_text(TrainerConfigText(schedule, EvaluationConfig(), execution));
  return result;
}

// The stored state's config is this run's when their texts are equal without execution.
const ConfigKey kKey = &WithoutExecutionBlock;

// A state of run `seed` before training step `next_step`.
RunState StateAt(int64_t next_step, uint64_t seed = 3) {
  RunState state;
  state.set_run_key(RunKey(ResultOf(seed)));
  state.set_next_step(next_step);
  *state.mutable_result() = ResultOf(seed);
  return state;
}

// The next_step of the state LoadNewest finds, and where; -1 for none.
std::pair<int64_t, std::string> Newest(RunStateStore& store, uint64_t seed = 3) {
  absl::StatusOr<std::optional<StoredRunState>> stored = store.LoadNewest(RunKey(ResultOf(seed)), kKey);
  EXPECT_OK(stored.status());
  if (!stored.ok() || !stored->has_value()) return {-1, ""};
  return {(*stored)->state.next_step(), (*stored)->path};
}

TEST(RunKeyTest, NamesEnvMethodAndSeedThenTheConfig) {
  results::RunResult result = ResultOf(7);
  result.set_config_text("total_steps: 20\n");
  EXPECT_EQ(RunKey(result), "ode / DR / seed 7\ntotal_steps: 20\n");
}

TEST(WithoutExecutionBlockTest, DropsTheTopLevelExecutionBlockAlone) {
  EXPECT_EQ(WithoutExecutionBlock("name: \"dr\"\nexecution {\n  gemm_threads: 2\n}\n"
                                  "schedule {\n  total_steps: 3\n}\n"),
            "name: \"dr\"\nschedule {\n  total_steps: 3\n}\n");
  // a nested message of that name is another thing
  EXPECT_EQ(WithoutExecutionBlock("a {\n  execution {\n  }\n}\n"), "a {\n  execution {\n  }\n}\n");
}

TEST(RunStateStoreTest, SaveKeepsThePreviousStateAtPrev) {
  const std::string path = StatePath("rotation");
  ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
  EXPECT_EQ(store.path(), path);
  EXPECT_EQ(Newest(store).first, -1);  // nothing yet
  ASSERT_OK_AND_ASSIGN(const size_t bytes, store.Save(StateAt(0)));
  EXPECT_EQ(bytes, StateAt(0).SerializeAsString().size());
  ASSERT_OK(store.Save(StateAt(60)).status());
  EXPECT_EQ(Newest(store), std::make_pair(int64_t{60}, path));
  ASSERT_TRUE(std::filesystem::exists(path + ".prev"));
  ASSERT_TRUE(std::filesystem::remove(path));
  EXPECT_EQ(Newest(store), std::make_pair(int64_t{0}, path + ".prev"));
}

TEST(RunStateStoreTest, ADamagedStateIsPassedOverForThePreviousOneOrNone) {
  const std::string path = StatePath("damaged");
  ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
  for (const int64_t step : {0, 60, 120}) ASSERT_OK(store.Save(StateAt(step)).status());
  // ".prev" holds 60's; a flipped bit in the newest
  ASSERT_OK_AND_ASSIGN(std::string bytes, ReadFile(path));
  bytes[bytes.size() / 2] ^= 0x20;
  ASSERT_OK(WriteFileAtomically(path, bytes));
  EXPECT_EQ(Newest(store), std::make_pair(int64_t{60}, path + ".prev"));
  // the damaged one is gone, so that the next save does not rotate it over the good one
  EXPECT_FALSE(std::filesystem::exists(path));
  ASSERT_OK(store.Save(StateAt(120)).status());
  EXPECT_EQ(Newest(store), std::make_pair(int64_t{120}, path));

  // killed between moving the newest state to ".prev" and writing the new one
  ASSERT_OK(store.Save(StateAt(180)).status());
  ASSERT_TRUE(std::filesystem::remove(path));
  EXPECT_EQ(Newest(store), std::make_pair(int64_t{120}, path + ".prev"));

  // both damaged (a torn newest, garbage as the previous): none, never garbage
  ASSERT_OK(store.Save(StateAt(180)).status());
  ASSERT_OK_AND_ASSIGN(bytes, ReadFile(path));
  ASSERT_OK(WriteFileAtomically(path, bytes.substr(0, bytes.size() / 3)));
  ASSERT_OK(WriteFileAtomically(path + ".prev", "not a run state"));
  EXPECT_EQ(Newest(store).first, -1);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".prev"));
}

TEST(RunStateStoreTest, AStateOfAnotherRunIsRefusedNamingTheFile) {
  const std::string path = StatePath("another");
  ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
  ASSERT_OK(store.Save(StateAt(60, /*seed=*/3)).status());
  EXPECT_THAT(store.LoadNewest(RunKey(ResultOf(4)), kKey).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       AllOf(HasSubstr("holds the state of another run (ode / DR / seed 3"),
                             HasSubstr(path))));
  ScheduleConfig other;
  other.set_batch_per_context(5);
  EXPECT_THAT(store.LoadNewest(RunKey(ResultOf(3, other)), kKey).status(),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("another config")));
}

TEST(RunStateStoreTest, ExecutionFieldsMayDifferFromTheSavedKey) {
  const std::string path = StatePath("execution");
  ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
  ASSERT_OK(store.Save(StateAt(120)).status());
  ExecutionConfig execution;
  execution.set_gemm_threads(2);
  execution.set_env_threads(2);
  execution.set_compiled_updates(false);
  ASSERT_OK_AND_ASSIGN(std::optional<StoredRunState> stored,
                       store.LoadNewest(RunKey(ResultOf(3, ScheduleConfig(), execution)), kKey));
  ASSERT_TRUE(stored.has_value());
  EXPECT_EQ(stored->state.next_step(), 120);
}

TEST(RunStateStoreTest, ASecondProcessOnTheSameRunIsRefused) {
  const std::string path = StatePath("locked");
  {
    ASSERT_OK_AND_ASSIGN(FileLock held, FileLock::Acquire(path + ".lock", "test"));
    EXPECT_THAT(RunStateStore::Open(path).status(),
                StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("is in use")));
  }
  {
    ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
    EXPECT_THAT(RunStateStore::Open(path).status(),
                StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr(path)));
  }
  EXPECT_OK(RunStateStore::Open(path).status());  // released with the store
}

TEST(RunStateStoreTest, OpenRemovesTheTemporariesAKilledWriteLeft) {
  const std::string path = StatePath("temporaries");
  ASSERT_OK(WriteFileAtomically(path + ".tmp.123.0", "torn"));
  ASSERT_OK(WriteFileAtomically(path + ".other", "kept"));
  ASSERT_OK(RunStateStore::Open(path).status());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp.123.0"));
  EXPECT_TRUE(std::filesystem::exists(path + ".other"));
}

TEST(RunStateStoreTest, RemoveRunStateRemovesEveryFileOfTheRun) {
  const std::string path = StatePath("remove");
  {
    ASSERT_OK_AND_ASSIGN(RunStateStore store, RunStateStore::Open(path));
    ASSERT_OK(store.Save(StateAt(0)).status());
    ASSERT_OK(store.Save(StateAt(60)).status());
  }
  ASSERT_OK(WriteFileAtomically(path + ".tmp.1.2", "torn"));
  ASSERT_OK(RemoveRunState(path));
  EXPECT_TRUE(std::filesystem::is_empty(std::filesystem::path(path).parent_path()));
  EXPECT_OK(RemoveRunState(path));  // nothing left to remove is not an error
}

// An agent whose whole state is a string.
class StringAgent : public Agent {
 public:
  std::string name() const override { return "string"; }
  int window() const override { return 2; }
  absl::Status Update(const TransitionBatch&) override { return absl::OkStatus(); }
  tensor::Tensor Act(const TransitionBatch& inputs, bool) override {
    return tensor::Tensor::Zeros({inputs.size(), 2});
  }
  absl::StatusOr<std::string> SaveState() const override { return state; }
  absl::Status LoadState(absl::string_view bytes, absl::string_view) override {
    state = std::string(bytes);
    return absl::OkStatus();
  }
  std::string state;
};

// The pieces of a DI run on two contexts with window 2, RunStateFields pointing at them.
struct RunPieces {
  StringAgent agent;
  std::unique_ptr<MultiContextReplayBuffer> replay;
  ActingEnv train;
  std::vector<int64_t> evaluation_episodes_started;
  Rng sampler{5, 4}, random_actions{5, 3};
  std::vector<double> episode_returns;
  double curve_sum = 0.0;
  int64_t curve_count = 0;

  explicit RunPieces(int num_evaluation_sets = 2)
      : evaluation_episodes_started(num_evaluation_sets) {
    absl::StatusOr<std::vector<envs::Context>> all =
        envs::MakeContextSet("di", envs::ContextSetKind::kTrain);
    EXPECT_OK(all.status());
    absl::StatusOr<std::unique_ptr<envs::VectorEnv>> env =
        envs::VectorEnv::Create("di", {(*all)[0], (*all)[19]}, 5, 0, {});
    EXPECT_OK(env.status());
    train = MakeActingEnv(*std::move(env), agent.window(), {});
    ReplayBufferOptions options;
    options.num_contexts = 2;
    options.capacity_per_context = 300;
    options.observation_dim = 4;
    options.action_dim = 2;
    options.window = 2;
    replay = std::make_unique<MultiContextReplayBuffer>(options);
    episode_returns.assign(2, 0.0);
  }

  RunStateFields Fields() {
    RunStateFields fields;
    fields.agent = &agent;
    fields.replay = replay.get();
    fields.train = &train;
    fields.evaluation_episodes_started = &evaluation_episodes_started;
    fields.sampler = &sampler;
    fields.random_actions = &random_actions;
    fields.episode_returns = &episode_returns;
    fields.curve_sum = &curve_sum;
    fields.curve_count = &curve_count;
    return fields;
  }

  // 30 random steps into the replay buffer, and every other field changed.
  void Advance() {
    ActingLoop loop(&agent, &random_actions, /*context_warm_up=*/false);
    EXPECT_OK(
        loop.BeginEpisodes(train, ActMode::kRandom, [this](int) { return train.env->Reset(); }));
    for (int i = 0; i < 2; ++i) replay->StartEpisode(i, train.env->timestep().observation(i));
    for (int t = 0; t < 30; ++t) {
      EXPECT_OK(
          loop.Step(train, ActMode::kRandom, [this](int i, const TransitionView& transition, bool) {
            replay->Add(i, transition);
            episode_returns[i] += transition.reward + 0.5;
          }));
    }
    agent.state = "the agent after 30 steps";
    evaluation_episodes_started = {4, 8};
    sampler.NextU64();
    curve_sum = 12.5;
    curve_count = 3;
  }
};

TEST(RunStateTest, CaptureThenRestoreGivesARunWhoseStateIsTheSame) {
  RunPieces run;
  run.Advance();
  results::RunResult result = ResultOf(5);
  result.add_evaluations()->set_step(120);
  ASSERT_OK_AND_ASSIGN(const RunState state, CaptureRunState(run.Fields(), 120, result));
  EXPECT_EQ(state.run_key(), RunKey(result));
  EXPECT_EQ(state.next_step(), 120);
  EXPECT_EQ(state.agent(), "the agent after 30 steps");
  EXPECT_EQ(state.result().evaluations(0).step(), 120);
  EXPECT_THAT(state.evaluation_episodes_started(), ::testing::ElementsAre(4, 8));
  EXPECT_EQ(state.curve_count(), 3);

  RunPieces restored;
  ASSERT_OK(RestoreRunState(state, restored.Fields()));
  ASSERT_OK_AND_ASSIGN(const RunState again, CaptureRunState(restored.Fields(), 120, result));
  EXPECT_EQ(again.SerializeAsString(), state.SerializeAsString());
  // and the restored pieces go on as the original ones
  EXPECT_EQ(restored.random_actions.NextU64(), run.random_actions.NextU64());
  EXPECT_EQ(restored.train.env->timestep().observations, run.train.env->timestep().observations);
}

TEST(RunStateTest, RestoreRefusesAStateOfOtherSizes) {
  RunPieces run;
  run.Advance();
  ASSERT_OK_AND_ASSIGN(const RunState state, CaptureRunState(run.Fields(), 0, ResultOf(5)));
  RunPieces three_sets(/*num_evaluation_sets=*/3);
  EXPECT_THAT(RestoreRunState(state, three_sets.Fields()),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("the run state has 2 episode flags, 2 running returns and 2 "
                                 "evaluation envs; this run has 2, 2 and 3")));
}

}  // namespace
}  // namespace ctxrl::rl
