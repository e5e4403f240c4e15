#include "rl/sac_config.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "base/text_proto.h"

namespace ctxrl::rl {
namespace {

absl::Status Bad(absl::string_view field, double value, absl::string_view expected) {
  return absl::InvalidArgumentError(
      absl::StrCat("SacConfig.", field, " = ", value, "; expected ", expected));
}

}  // namespace

absl::Status ValidateSacConfig(const SacConfig& c) {
  for (int i = 0; i < c.hidden_sizes_size(); ++i) {
    if (c.hidden_sizes(i) <= 0) {
      return Bad(absl::StrCat("hidden_sizes[", i, "]"), c.hidden_sizes(i), "> 0");
    }
  }
  if (!std::isfinite(c.log_std_min())) return Bad("log_std_min", c.log_std_min(), "finite");
  if (!(c.log_std_max() > c.log_std_min()) || !std::isfinite(c.log_std_max())) {
    return Bad("log_std_max", c.log_std_max(),
               absl::StrCat("finite and > log_std_min = ", c.log_std_min()));
  }
  if (!(c.discount() >= 0 && c.discount() <= 1)) return Bad("discount", c.discount(), "in [0, 1]");
  if (!(c.tau() > 0 && c.tau() <= 1)) return Bad("tau", c.tau(), "in (0, 1]");
  if (c.target_network_frequency() < 1) {
    return Bad("target_network_frequency", c.target_network_frequency(), ">= 1");
  }
  if (c.policy_frequency() < 1) return Bad("policy_frequency", c.policy_frequency(), ">= 1");
  if (!std::isfinite(c.initial_log_alpha())) {
    return Bad("initial_log_alpha", c.initial_log_alpha(), "finite");
  }
  if (!(c.fixed_alpha() > 0) || !std::isfinite(c.fixed_alpha())) {
    return Bad("fixed_alpha", c.fixed_alpha(), "finite and > 0");
  }
  if (c.has_target_entropy() && !std::isfinite(c.target_entropy())) {
    return Bad("target_entropy", c.target_entropy(), "finite");
  }
  const std::pair<const char*, double> rates[] = {
      {"actor_learning_rate", c.actor_learning_rate()},
      {"critic_learning_rate", c.critic_learning_rate()},
      {"alpha_learning_rate", c.alpha_learning_rate()}};
  for (const auto& [name, rate] : rates) {
    if (!(rate > 0) || !std::isfinite(rate)) return Bad(name, rate, "finite and > 0");
  }
  return absl::OkStatus();
}

absl::StatusOr<SacConfig> ParseSacConfig(absl::string_view text) {
  SacConfig config;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "SacConfig", &config));
  CTXRL_RETURN_IF_ERROR(ValidateSacConfig(config));
  return config;
}

std::vector<int64_t> HiddenSizes(const SacConfig& config) {
  if (config.hidden_sizes_size() == 0) return {256, 256};
  return std::vector<int64_t>(config.hidden_sizes().begin(), config.hidden_sizes().end());
}

}  // namespace ctxrl::rl
