// File: contextual/run_config.h
//
// Reading, validation and identity of a RunConfig (contextual/run_config.proto), the one config
// format of a run: presets, sweeps' variants, train's --config and RunResult.config_text.
// Every reader goes through ReadRunConfig, which also reads the format before the split (a
// SacConfig beside a MethodConfig, or a bare SacConfig) through the one conversion of
// contextual/legacy_run_config.h.
//
//   CTXRL_ASSIGN_OR_RETURN(RunConfig overrides, ReadRunConfig("method { encoder { mask_rate: 0.4 } }"));
//   MergeOverrides(overrides, &preset);                    // base/text_proto.h
//   CTXRL_RETURN_IF_ERROR(ValidateRunConfig(preset));
#ifndef CTXRL_CONTEXTUAL_RUN_CONFIG_H_
#define CTXRL_CONTEXTUAL_RUN_CONFIG_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/run_config.pb.h"

namespace ctxrl::contextual {

// OK if the config can run: a name, the trainer's fields in range (rl/trainer_config.h), and
// the agent's (ValidateMethodConfig with its SacConfig, or ValidateAmagoConfig). Whether the
// name is registered and the agent is the one its method needs is the registry's to say.
absl::Status ValidateRunConfig(const RunConfig& config);

// The RunConfig `text` says, not validated (an override sets only what it changes): text in
// this format, or else wholly in the old one, converted. InvalidArgument with the parser's
// line and column otherwise, and, when it names a field of the old format, what replaced it
// ("`total_steps` is `schedule.total_steps` now"); the conversion's errors.
absl::StatusOr<RunConfig> ReadRunConfig(absl::string_view text);

// ReadRunConfig, then ValidateRunConfig: a whole config (a preset, a config_text).
absl::StatusOr<RunConfig> ParseRunConfig(absl::string_view text);

// What makes two config texts the same run: the config read (any format), without its
// execution fields (they never change the numbers, docs/protocol.md "Seeding") and with an
// empty agent, schedule or evaluation message dropped (the same defaults), printed. Runs
// whose texts have equal keys are one run: one may resume the other's state, and reports
// count them as one configuration. A text that does not read is its own key.
std::string RunConfigKey(absl::string_view config_text);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_RUN_CONFIG_H_
