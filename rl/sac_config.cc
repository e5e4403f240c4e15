#include "rl/sac_config.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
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
  if (c.num_train_envs() < 1 || c.num_train_envs() > 20) {
    return Bad("num_train_envs", c.num_train_envs(), "in [1, 20]");
  }
  if (c.buffer_capacity() < c.num_train_envs() * 2) {
    return Bad("buffer_capacity", static_cast<double>(c.buffer_capacity()),
               ">= 2 per training context");
  }
  if (c.batch_per_context() < 1) return Bad("batch_per_context", c.batch_per_context(), ">= 1");
  if (c.learning_starts() < 1) {
    return Bad("learning_starts", static_cast<double>(c.learning_starts()), ">= 1");
  }
  if (c.total_steps() < 0) return Bad("total_steps", static_cast<double>(c.total_steps()), ">= 0");
  if (c.eval_every() < 1) return Bad("eval_every", static_cast<double>(c.eval_every()), ">= 1");
  if (c.eval_episodes() < 1) return Bad("eval_episodes", c.eval_episodes(), ">= 1");
  if (c.eval_side_by_side() < 0 || c.eval_side_by_side() > c.eval_episodes()) {
    return Bad("eval_side_by_side", c.eval_side_by_side(),
               absl::StrCat("in [0, eval_episodes = ", c.eval_episodes(), "]"));
  }
  if (c.env_threads() < 1) return Bad("env_threads", c.env_threads(), ">= 1");
  if (c.representation_stride() < 0) {
    return Bad("representation_stride", c.representation_stride(), ">= 0");
  }
  if (c.diagnostics_every() < 0) {
    return Bad("diagnostics_every", static_cast<double>(c.diagnostics_every()), ">= 0");
  }
  if (c.gemm_threads() < 1 || c.gemm_threads() > 64) {
    return Bad("gemm_threads", c.gemm_threads(), "in [1, 64]");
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

std::string SacConfigToText(const SacConfig& config) {
  return TextProtoString(config);
}

std::string WithoutExecutionFields(absl::string_view config_text) {
  constexpr absl::string_view kExecutionFields[] = {"gemm_threads:", "env_threads:",
                                                    "compiled_updates:", "diagnostics_every:"};
  std::vector<absl::string_view> kept;
  for (absl::string_view line : absl::StrSplit(config_text, '\n')) {
    const absl::string_view field = absl::StripLeadingAsciiWhitespace(line);
    if (std::none_of(std::begin(kExecutionFields), std::end(kExecutionFields),
                     [&](absl::string_view name) { return absl::StartsWith(field, name); })) {
      kept.push_back(line);
    }
  }
  return absl::StrJoin(kept, "\n");
}

}  // namespace ctxrl::rl
