// File: rl/sac_config.h
//
// Validation and text-format parsing of SacConfig (rl/sac_config.proto).
//
//   CTXRL_ASSIGN_OR_RETURN(SacConfig config, ParseSacConfig("total_steps: 20000"));
#ifndef CTXRL_RL_SAC_CONFIG_H_
#define CTXRL_RL_SAC_CONFIG_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "rl/sac_config.pb.h"

namespace ctxrl::rl {

// OK if every field is in the range its comment in sac_config.proto states; otherwise
// InvalidArgument naming the first offending field and its value, e.g.
// "SacConfig.tau = 1.5; expected in (0, 1]".
absl::Status ValidateSacConfig(const SacConfig& config);

// Parses protobuf text format. InvalidArgument with the parser's message (line, column) for
// malformed text or an unknown field name; then ValidateSacConfig's errors.
absl::StatusOr<SacConfig> ParseSacConfig(absl::string_view text);

// hidden_sizes, or [256, 256] when empty.
std::vector<int64_t> HiddenSizes(const SacConfig& config);

// The config in text format (for RunResult.config_text).
std::string SacConfigToText(const SacConfig& config);

// A config's text (SacConfigToText, or TextProtoString of a config holding a SacConfig: one
// field per line) without the execution fields that never change a run's numbers —
// gemm_threads, env_threads and compiled_updates (docs/protocol.md, "Seeding") — and
// diagnostics_every, which only chooses what is recorded. Two runs whose
// texts are equal after this are the same run: one may resume the other's state, and a sweep
// counts either as done.
std::string WithoutExecutionFields(absl::string_view config_text);

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_SAC_CONFIG_H_
