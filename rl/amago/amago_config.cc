#include "rl/amago/amago_config.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "envs/context_sets.h"

namespace ctxrl::rl::amago {
namespace {

absl::Status Bad(absl::string_view field, absl::string_view value, absl::string_view expected) {
  return absl::InvalidArgumentError(
      absl::StrCat("AmagoConfig.", field, " = ", value, "; expected ", expected));
}

absl::Status Positive(absl::string_view field, double value) {
  return value > 0 ? absl::OkStatus() : Bad(field, absl::StrCat(value), "> 0");
}

absl::Status InRange(absl::string_view field, int64_t value, int64_t lo, int64_t hi,
                     absl::string_view hi_name = "") {
  if (value >= lo && value <= hi) return absl::OkStatus();
  return Bad(field, absl::StrCat(value),
             absl::StrCat("in [", lo, ", ", hi_name, hi_name.empty() ? "" : " = ", hi, "]"));
}

absl::Status UnitOpen(absl::string_view field, double value) {
  return value > 0 && value < 1 ? absl::OkStatus() : Bad(field, absl::StrCat(value), "in (0, 1)");
}

absl::Status Widths(absl::string_view field, const google::protobuf::RepeatedField<int32_t>& w) {
  for (int i = 0; i < w.size(); ++i) {
    if (w[i] <= 0) return Bad(absl::StrCat(field, "[", i, "]"), absl::StrCat(w[i]), "> 0");
  }
  return absl::OkStatus();
}

std::vector<int64_t> OrDefault(const google::protobuf::RepeatedField<int32_t>& w,
                               std::vector<int64_t> fallback) {
  if (w.empty()) return fallback;
  return {w.begin(), w.end()};
}

}  // namespace

absl::Status ValidateAmagoConfig(const AmagoConfig& c) {
  if (c.window() < 0 || c.window() > kMaxWindow) {
    return Bad("window", absl::StrCat(c.window()),
               absl::StrCat("in [0, ", kMaxWindow, "] (0: the env's)"));
  }
  CTXRL_RETURN_IF_ERROR(Widths("tstep_hidden_sizes", c.tstep_hidden_sizes()));
  CTXRL_RETURN_IF_ERROR(Positive("tstep_output_dim", c.tstep_output_dim()));
  CTXRL_RETURN_IF_ERROR(UnitOpen("input_norm_beta", c.input_norm_beta()));
  if (c.traj_encoder() == TRAJ_ENCODER_UNSPECIFIED) {
    return Bad("traj_encoder", TrajEncoderKind_Name(c.traj_encoder()),
               "TRAJ_ENCODER_GRU or TRAJ_ENCODER_FF");
  }
  CTXRL_RETURN_IF_ERROR(Positive("gru_layers", c.gru_layers()));
  CTXRL_RETURN_IF_ERROR(Positive("gru_hidden", c.gru_hidden()));
  CTXRL_RETURN_IF_ERROR(Positive("state_dim", c.state_dim()));
  CTXRL_RETURN_IF_ERROR(Positive("ff_hidden", c.ff_hidden()));
  CTXRL_RETURN_IF_ERROR(Widths("actor_hidden_sizes", c.actor_hidden_sizes()));
  if (!(c.log_std_low() < c.log_std_high())) {
    return Bad("log_std_low", absl::StrCat(c.log_std_low()),
               absl::StrCat("< log_std_high = ", c.log_std_high()));
  }
  if (c.critic_kind() == CRITIC_KIND_UNSPECIFIED) {
    return Bad("critic_kind", CriticKind_Name(c.critic_kind()),
               "CRITIC_KIND_TWO_HOT or CRITIC_KIND_SCALAR_POPART");
  }
  CTXRL_RETURN_IF_ERROR(InRange("num_critics", c.num_critics(), 1, kMaxCritics));
  CTXRL_RETURN_IF_ERROR(
      InRange("num_critics_td", c.num_critics_td(), 1, c.num_critics(), "num_critics"));
  if (c.subset_reduction() == SUBSET_REDUCTION_UNSPECIFIED) {
    return Bad("subset_reduction", SubsetReduction_Name(c.subset_reduction()),
               "SUBSET_REDUCTION_MEAN or SUBSET_REDUCTION_MIN");
  }
  CTXRL_RETURN_IF_ERROR(Widths("critic_hidden_sizes", c.critic_hidden_sizes()));
  if (c.num_bins() < 2) return Bad("num_bins", absl::StrCat(c.num_bins()), ">= 2");
  if (!(c.min_return() < c.max_return())) {
    return Bad("min_return", absl::StrCat(c.min_return()),
               absl::StrCat("< max_return = ", c.max_return()));
  }
  CTXRL_RETURN_IF_ERROR(UnitOpen("popart_beta", c.popart_beta()));
  CTXRL_RETURN_IF_ERROR(Positive("popart_init_nu", c.popart_init_nu()));
  for (int i = 0; i < c.gammas_size(); ++i) {
    if (!(c.gammas(i) >= 0 && c.gammas(i) < 1)) {
      return Bad(absl::StrCat("gammas[", i, "]"), absl::StrCat(c.gammas(i)), "in [0, 1)");
    }
  }
  if (!(c.gamma() >= 0 && c.gamma() < 1)) {
    return Bad("gamma", absl::StrCat(c.gamma()), "in [0, 1)");
  }
  CTXRL_RETURN_IF_ERROR(Positive("reward_multiplier", c.reward_multiplier()));
  if (!(c.tau() > 0 && c.tau() <= 1)) return Bad("tau", absl::StrCat(c.tau()), "in (0, 1]");
  if (!(c.online_coeff() >= 0)) {
    return Bad("online_coeff", absl::StrCat(c.online_coeff()), ">= 0");
  }
  if (!(c.offline_coeff() >= 0)) {
    return Bad("offline_coeff", absl::StrCat(c.offline_coeff()), ">= 0");
  }
  if (c.online_coeff() == 0 && c.offline_coeff() == 0) {
    return Bad("offline_coeff", "0", "> 0 when online_coeff = 0 (nothing would train the actor)");
  }
  if (c.filter() == FILTER_KIND_UNSPECIFIED) {
    return Bad("filter", FilterKind_Name(c.filter()), "FILTER_KIND_BINARY or FILTER_KIND_EXP");
  }
  CTXRL_RETURN_IF_ERROR(InRange("num_actions_for_value", c.num_actions_for_value(), 1, 16));
  CTXRL_RETURN_IF_ERROR(InRange("num_actions_for_target", c.num_actions_for_target(), 1, 16));
  CTXRL_RETURN_IF_ERROR(Positive("critic_loss_weight", c.critic_loss_weight()));
  CTXRL_RETURN_IF_ERROR(Positive("learning_rate", c.learning_rate()));
  if (!(c.weight_decay() >= 0)) {
    return Bad("weight_decay", absl::StrCat(c.weight_decay()), ">= 0");
  }
  if (c.lr_warmup_steps() < 0) {
    return Bad("lr_warmup_steps", absl::StrCat(c.lr_warmup_steps()), ">= 0");
  }
  CTXRL_RETURN_IF_ERROR(Positive("grad_clip", c.grad_clip()));
  if (!(c.eps_start() >= 0 && c.eps_start() <= 1)) {
    return Bad("eps_start", absl::StrCat(c.eps_start()), "in [0, 1]");
  }
  if (!(c.eps_end() >= 0 && c.eps_end() <= c.eps_start())) {
    return Bad("eps_end", absl::StrCat(c.eps_end()),
               absl::StrCat("in [0, eps_start = ", c.eps_start(), "]"));
  }
  if (c.eps_anneal_steps() <= 0) {
    return Bad("eps_anneal_steps", absl::StrCat(c.eps_anneal_steps()), "> 0");
  }
  return absl::OkStatus();
}

absl::StatusOr<AmagoConfig> ParseAmagoConfig(absl::string_view text) {
  AmagoConfig config;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "AmagoConfig", &config));
  CTXRL_RETURN_IF_ERROR(ValidateAmagoConfig(config));
  return config;
}

int AmagoWindow(const AmagoConfig& config, const std::string& env) {
  if (config.window() > 0) return config.window();
  // the paper's context window (Table 3), DMASH's context_size = AMAGO's max_seq_len
  return envs::IsMujocoEnv(env) ? 128 : 24;
}

std::vector<double> Gammas(const AmagoConfig& config) {
  std::vector<double> gammas(config.gammas().begin(), config.gammas().end());
  if (gammas.empty()) gammas = {0.1, 0.9, 0.95, 0.97, 0.99, 0.995};
  gammas.push_back(config.gamma());
  return gammas;
}

std::vector<int64_t> TstepHiddenSizes(const AmagoConfig& config) {
  return OrDefault(config.tstep_hidden_sizes(), {512, 512});
}

std::vector<int64_t> ActorHiddenSizes(const AmagoConfig& config) {
  return OrDefault(config.actor_hidden_sizes(), {256, 256});
}

std::vector<int64_t> CriticHiddenSizes(const AmagoConfig& config) {
  return OrDefault(config.critic_hidden_sizes(), {256, 256});
}

}  // namespace ctxrl::rl::amago
