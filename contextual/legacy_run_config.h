// File: contextual/legacy_run_config.h
//
// The one conversion from the config format before the run config was split
// (contextual/legacy_run_config.proto: a SacConfig holding the learner, schedule, evaluation and
// execution, beside a MethodConfig holding the method's name and Amago's config) to a RunConfig
// (contextual/run_config.proto). Each old field has one new place, listed once
// (MovedFields()), which also serves the error that names an old field in a new-format text.
// contextual/run_config.h's readers call it; nothing else should.
#ifndef CTXRL_CONTEXTUAL_LEGACY_RUN_CONFIG_H_
#define CTXRL_CONTEXTUAL_LEGACY_RUN_CONFIG_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/legacy_run_config.pb.h"
#include "contextual/run_config.pb.h"

namespace ctxrl::contextual {

// An old field's path ("sac.eval_every", "method.name") and where it is now
// ("evaluation.every", "name"). For Amago's runs the learner's fields ("sac.tau", ...) have no
// place: Amago never read them.
struct MovedField {
  std::string old_path;
  std::string new_path;
};
const std::vector<MovedField>& MovedFields();

// The RunConfig that `legacy` says, field by field: only the fields set in `legacy` are set.
// InvalidArgument naming the field for a SAC learner field in an Amago config
// (`method { amago { } }`), which the old format accepted and ignored.
absl::StatusOr<RunConfig> ConvertLegacyRunConfig(const LegacyRunConfig& legacy);

// The message type and field a ParseTextProto error names as unknown ('Message type "T" has no
// field named "F"'); both empty when it names none.
struct UnknownField {
  std::string type;
  std::string field;
};
UnknownField UnknownFieldOf(absl::string_view parse_error);

// For a parser error that names a field the text gives in the old format ('... has no field
// named "total_steps"'), what replaced it: "`total_steps` is `schedule.total_steps` now (...)";
// "" when the error names no old field.
std::string MovedFieldHint(absl::string_view parse_error);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_LEGACY_RUN_CONFIG_H_
