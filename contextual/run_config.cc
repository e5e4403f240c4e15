#include "contextual/run_config.h"

#include <cstdio>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/legacy_run_config.h"
#include "contextual/method_config.h"
#include "contextual/method_config.pb.h"
#include "google/protobuf/descriptor.h"
#include "rl/amago/amago_config.h"
#include "rl/trainer_config.h"
#include "rl/trainer_config.pb.h"

namespace ctxrl::contextual {
namespace {

// Where a ParseTextProto error says the parser stopped ("line L, column C"), as (L, C); (0, 0)
// when it says nothing.
std::pair<int, int> ErrorPosition(const absl::Status& error) {
  int line = 0, column = 0;
  const absl::string_view message = error.message();
  const size_t at = message.find("line ");
  if (at != absl::string_view::npos) {
    std::sscanf(std::string(message.substr(at)).c_str(), "line %d, column %d", &line, &column);
  }
  return {line, column};
}

// Whether a parser error's unknown field ('has no field named "X"') is a field of today's
// format, so that the text it stopped in mixes the two.
bool NamesACurrentField(const absl::Status& error) {
  const std::string field = UnknownFieldOf(error.message()).field;
  if (field.empty()) return false;
  for (const google::protobuf::Descriptor* type :
       {RunConfig::descriptor(), MethodConfig::descriptor(), rl::ScheduleConfig::descriptor(),
        rl::EvaluationConfig::descriptor(), rl::ExecutionConfig::descriptor()}) {
    if (type->FindFieldByName(field) != nullptr) return true;
  }
  return false;
}

}  // namespace

absl::Status ValidateRunConfig(const RunConfig& config) {
  if (config.name().empty()) {
    return absl::InvalidArgumentError("RunConfig.name is empty; expected a method name");
  }
  CTXRL_RETURN_IF_ERROR(
      rl::ValidateTrainerConfig(config.schedule(), config.evaluation(), config.execution()));
  if (config.has_amago()) return rl::amago::ValidateAmagoConfig(config.amago());
  return ValidateMethodConfig(config.method());
}

absl::StatusOr<RunConfig> ReadRunConfig(absl::string_view text) {
  RunConfig config;
  const absl::Status current = ParseTextProto(text, "RunConfig", &config);
  if (current.ok()) return config;
  // the old format: a RunConfig of SacConfig and MethodConfig, or a bare SacConfig
  LegacyRunConfig legacy;
  const absl::Status old = ParseTextProto(text, "RunConfig", &legacy);
  if (old.ok()) return ConvertLegacyRunConfig(legacy);
  const absl::Status bare = ParseTextProto(text, "RunConfig", legacy.mutable_sac());
  if (bare.ok()) return ConvertLegacyRunConfig(legacy);
  // neither. A text in the old format with a typo is best told of the typo: the old reading
  // got further, stopped at a field neither format has. A text that mixes the formats is best
  // told where the old field went.
  const absl::Status& furthest = ErrorPosition(old) > ErrorPosition(bare) ? old : bare;
  if (ErrorPosition(furthest) > ErrorPosition(current) && !NamesACurrentField(furthest)) {
    return absl::InvalidArgumentError(
        absl::StrCat(furthest.message(), " (read as the old format, docs/experiments.md, "
                                         "\"Config format\")"));
  }
  const std::string hint = MovedFieldHint(current.message());
  if (hint.empty()) return current;
  return absl::InvalidArgumentError(absl::StrCat(current.message(), " ", hint));
}

absl::StatusOr<RunConfig> ParseRunConfig(absl::string_view text) {
  CTXRL_ASSIGN_OR_RETURN(RunConfig config, ReadRunConfig(text));
  CTXRL_RETURN_IF_ERROR(ValidateRunConfig(config));
  return config;
}

std::string RunConfigKey(absl::string_view config_text) {
  absl::StatusOr<RunConfig> config = ReadRunConfig(config_text);
  if (!config.ok()) return std::string(config_text);
  config->clear_execution();
  // an empty schedule or evaluation block (today's binaries write them) is their defaults
  if (config->schedule().ByteSizeLong() == 0) config->clear_schedule();
  if (config->evaluation().ByteSizeLong() == 0) config->clear_evaluation();
  if (config->agent_case() == RunConfig::kMethod && config->method().ByteSizeLong() == 0) {
    config->clear_agent();
  }
  if (config->agent_case() == RunConfig::kAmago && config->amago().ByteSizeLong() == 0) {
    config->clear_agent();
  }
  return TextProtoString(*config);
}

}  // namespace ctxrl::contextual
