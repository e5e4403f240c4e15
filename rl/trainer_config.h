// File: rl/trainer_config.h
//
// Validation of what the training loop reads of a run's config (rl/trainer_config.proto): its
// schedule, evaluation and execution.
//
//   CTXRL_RETURN_IF_ERROR(ValidateTrainerConfig(schedule, evaluation, execution));
#ifndef CTXRL_RL_TRAINER_CONFIG_H_
#define CTXRL_RL_TRAINER_CONFIG_H_

#include <string>

#include "absl/status/status.h"
#include "rl/trainer_config.pb.h"

namespace ctxrl::rl {

// OK if every field is in the range its comment in trainer_config.proto states; otherwise
// InvalidArgument naming the first offending field and its value, e.g.
// "schedule.num_train_envs = 0; expected in [1, 20]".
absl::Status ValidateTrainerConfig(const ScheduleConfig& schedule,
                                   const EvaluationConfig& evaluation,
                                   const ExecutionConfig& execution);

// The three as the text of a RunConfig holding only them ("schedule { ... }" and so on, the
// unset ones left out): RunResult.config_text when the caller gives none.
std::string TrainerConfigText(const ScheduleConfig& schedule, const EvaluationConfig& evaluation,
                              const ExecutionConfig& execution);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_TRAINER_CONFIG_H_
