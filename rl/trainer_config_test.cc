#include "rl/trainer_config.h"

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

TEST(TrainerConfigTest, DefaultsFollowTheReferenceSchedule) {
  const ScheduleConfig schedule;
  const EvaluationConfig evaluation;
  const ExecutionConfig execution;
  EXPECT_OK(ValidateTrainerConfig(schedule, evaluation, execution));
  EXPECT_EQ(schedule.num_train_envs() * schedule.batch_per_context(), 240);
  EXPECT_EQ(schedule.learning_starts(), 5000);
  EXPECT_EQ(schedule.total_steps(), 100000);
  EXPECT_FALSE(schedule.terminal_on_truncation());
  EXPECT_EQ(evaluation.every(), 5000);
  EXPECT_EQ(evaluation.episodes(), 10);
  EXPECT_EQ(execution.gemm_threads(), 1);
  EXPECT_TRUE(execution.compiled_updates());
}

TEST(TrainerConfigTest, ValidationNamesTheFieldAndValue) {
  struct Case {
    void (*set)(ScheduleConfig&, EvaluationConfig&, ExecutionConfig&);
    const char* message;
  };
  const Case cases[] = {
      {[](ScheduleConfig& s, EvaluationConfig&, ExecutionConfig&) { s.set_num_train_envs(21); },
       "schedule.num_train_envs = 21; expected in [1, 20]"},
      {[](ScheduleConfig& s, EvaluationConfig&, ExecutionConfig&) { s.set_buffer_capacity(10); },
       "schedule.buffer_capacity = 10"},
      {[](ScheduleConfig& s, EvaluationConfig&, ExecutionConfig&) { s.set_batch_per_context(0); },
       "schedule.batch_per_context = 0"},
      {[](ScheduleConfig& s, EvaluationConfig&, ExecutionConfig&) { s.set_learning_starts(0); },
       "schedule.learning_starts = 0"},
      {[](ScheduleConfig& s, EvaluationConfig&, ExecutionConfig&) { s.set_total_steps(-5); },
       "schedule.total_steps = -5"},
      {[](ScheduleConfig&, EvaluationConfig& e, ExecutionConfig&) { e.set_every(0); },
       "evaluation.every = 0"},
      {[](ScheduleConfig&, EvaluationConfig& e, ExecutionConfig&) { e.set_episodes(0); },
       "evaluation.episodes = 0"},
      {[](ScheduleConfig&, EvaluationConfig& e, ExecutionConfig&) { e.set_side_by_side(11); },
       "evaluation.side_by_side = 11; expected in [0, evaluation.episodes = 10]"},
      {[](ScheduleConfig&, EvaluationConfig& e, ExecutionConfig&) { e.set_side_by_side(-1); },
       "evaluation.side_by_side = -1"},
      {[](ScheduleConfig&, EvaluationConfig& e, ExecutionConfig&) {
         e.set_representation_stride(-1);
       },
       "evaluation.representation_stride = -1"},
      {[](ScheduleConfig&, EvaluationConfig&, ExecutionConfig& x) { x.set_env_threads(0); },
       "execution.env_threads = 0"},
      {[](ScheduleConfig&, EvaluationConfig&, ExecutionConfig& x) { x.set_gemm_threads(65); },
       "execution.gemm_threads = 65"},
      {[](ScheduleConfig&, EvaluationConfig&, ExecutionConfig& x) {
         x.set_diagnostics_every(-1);
       },
       "execution.diagnostics_every = -1"},
  };
  for (const Case& c : cases) {
    ScheduleConfig schedule;
    EvaluationConfig evaluation;
    ExecutionConfig execution;
    c.set(schedule, evaluation, execution);
    EXPECT_THAT(ValidateTrainerConfig(schedule, evaluation, execution),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.message;
  }
}

TEST(TrainerConfigTest, TextIsARunConfigOfTheSetPartsOnly) {
  ScheduleConfig schedule;
  EvaluationConfig evaluation;
  ExecutionConfig execution;
  EXPECT_EQ(TrainerConfigText(schedule, evaluation, execution), "");
  schedule.set_total_steps(20);
  schedule.set_learning_starts(10);
  execution.set_gemm_threads(2);
  EXPECT_EQ(TrainerConfigText(schedule, evaluation, execution),
            "schedule {\n  learning_starts: 10\n  total_steps: 20\n}\n"
            "execution {\n  gemm_threads: 2\n}\n");
}

}  // namespace
}  // namespace ctxrl::rl
