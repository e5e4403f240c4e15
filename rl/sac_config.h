// File: rl/sac_config.h
//
// Validation and text-format parsing of SacConfig (rl/sac_config.proto).
//
//   CTXRL_ASSIGN_OR_RETURN(SacConfig config, ParseSacConfig("total_steps: 20000"));
#ifndef CTXRL_RL_SAC_CONFIG_H_
#define CTXRL_RL_SAC_CONFIG_H_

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

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_SAC_CONFIG_H_
