#include "rl/trainer_config.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "base/text_proto.h"

namespace ctxrl::rl {
namespace {

absl::Status Bad(absl::string_view field, double value, absl::string_view expected) {
  return absl::InvalidArgumentError(absl::StrCat(field, " = ", value, "; expected ", expected));
}

// "name {\n  field: value\n}\n", or "" for a message with nothing set.
std::string Block(absl::string_view name, const google::protobuf::Message& message) {
  const std::string fields = TextProtoString(message);
  if (fields.empty()) return "";
  std::string indented = absl::StrCat("  ", absl::StrReplaceAll(fields, {{"\n", "\n  "}}));
  indented.resize(indented.size() - 2);  // the last line's indent
  return absl::StrCat(name, " {\n", indented, "}\n");
}

}  // namespace

absl::Status ValidateTrainerConfig(const ScheduleConfig& s, const EvaluationConfig& e,
                                   const ExecutionConfig& x) {
  if (s.num_train_envs() < 1 || s.num_train_envs() > 20) {
    return Bad("schedule.num_train_envs", s.num_train_envs(), "in [1, 20]");
  }
  if (s.buffer_capacity() < s.num_train_envs() * 2) {
    return Bad("schedule.buffer_capacity", static_cast<double>(s.buffer_capacity()),
               ">= 2 per training context");
  }
  if (s.batch_per_context() < 1) {
    return Bad("schedule.batch_per_context", s.batch_per_context(), ">= 1");
  }
  if (s.learning_starts() < 1) {
    return Bad("schedule.learning_starts", static_cast<double>(s.learning_starts()), ">= 1");
  }
  if (s.total_steps() < 0) {
    return Bad("schedule.total_steps", static_cast<double>(s.total_steps()), ">= 0");
  }
  if (e.every() < 1) return Bad("evaluation.every", static_cast<double>(e.every()), ">= 1");
  if (e.episodes() < 1) return Bad("evaluation.episodes", e.episodes(), ">= 1");
  if (e.side_by_side() < 0 || e.side_by_side() > e.episodes()) {
    return Bad("evaluation.side_by_side", e.side_by_side(),
               absl::StrCat("in [0, evaluation.episodes = ", e.episodes(), "]"));
  }
  if (e.representation_stride() < 0) {
    return Bad("evaluation.representation_stride", e.representation_stride(), ">= 0");
  }
  if (x.env_threads() < 1) return Bad("execution.env_threads", x.env_threads(), ">= 1");
  if (x.gemm_threads() < 1 || x.gemm_threads() > 64) {
    return Bad("execution.gemm_threads", x.gemm_threads(), "in [1, 64]");
  }
  if (x.diagnostics_every() < 0) {
    return Bad("execution.diagnostics_every", static_cast<double>(x.diagnostics_every()),
               ">= 0");
  }
  return absl::OkStatus();
}

std::string TrainerConfigText(const ScheduleConfig& schedule, const EvaluationConfig& evaluation,
                              const ExecutionConfig& execution) {
  return absl::StrCat(Block("schedule", schedule), Block("evaluation", evaluation),
                      Block("execution", execution));
}

}  // namespace ctxrl::rl
