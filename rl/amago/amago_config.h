// File: rl/amago/amago_config.h
//
// Validation, text format and resolved defaults of AmagoConfig (rl/amago/amago_config.proto).
//
//   CTXRL_ASSIGN_OR_RETURN(AmagoConfig config, ParseAmagoConfig("traj_encoder: TRAJ_ENCODER_FF"));
//   const int k = AmagoWindow(config, "cartpole");   // 128
#ifndef CTXRL_RL_AMAGO_AMAGO_CONFIG_H_
#define CTXRL_RL_AMAGO_AMAGO_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "rl/amago/amago_config.pb.h"

namespace ctxrl::rl::amago {

// The largest window (sequence length) a config may ask for.
inline constexpr int kMaxWindow = 1000;
// The largest critic ensemble.
inline constexpr int kMaxCritics = 32;

// OK if every field is in the range its comment in amago_config.proto states; otherwise
// InvalidArgument naming the first offending field and its value, e.g.
// "AmagoConfig.num_critics_td = 5; expected in [1, num_critics = 4]".
absl::Status ValidateAmagoConfig(const AmagoConfig& config);

// Text format (unknown fields rejected, with line and column), then ValidateAmagoConfig.
absl::StatusOr<AmagoConfig> ParseAmagoConfig(absl::string_view text);

// K for `env`: config.window, or when it is 0 the paper's 24, 128 for cartpole, ball_in_cup
// and walker.
int AmagoWindow(const AmagoConfig& config, const std::string& env);

// Every discount the agent trains, the extra ones (gammas, or AMAGO's six when empty) then the
// acting one (gamma) last: G = gammas + 1 entries.
std::vector<double> Gammas(const AmagoConfig& config);

// The list fields, or AMAGO's defaults when empty: [512, 512], [256, 256], [256, 256].
std::vector<int64_t> TstepHiddenSizes(const AmagoConfig& config);
std::vector<int64_t> ActorHiddenSizes(const AmagoConfig& config);
std::vector<int64_t> CriticHiddenSizes(const AmagoConfig& config);

}  // namespace ctxrl::rl::amago

#endif  // CTXRL_RL_AMAGO_AMAGO_CONFIG_H_
