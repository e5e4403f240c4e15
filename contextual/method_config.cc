#include "contextual/method_config.h"

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "rl/sac_config.h"

namespace ctxrl::contextual {
namespace {

absl::Status Bad(absl::string_view field, absl::string_view value, absl::string_view expected) {
  return absl::InvalidArgumentError(
      absl::StrCat("MethodConfig.", field, " = ", value, "; expected ", expected));
}

absl::Status ValidateEncoderConfig(const EncoderConfig& e) {
  const auto positive = [](absl::string_view field, int64_t value) {
    return value > 0 ? absl::OkStatus() : Bad(field, absl::StrCat(value), "> 0");
  };
  if (e.window() < 0) return Bad("encoder.window", absl::StrCat(e.window()), ">= 0 (0: the env's)");
  if (!(e.subset_fraction() > 0 && e.subset_fraction() <= 1)) {
    return Bad("encoder.subset_fraction", absl::StrCat(e.subset_fraction()), "in (0, 1]");
  }
  if (!(e.mask_rate() >= 0 && e.mask_rate() < 1)) {
    return Bad("encoder.mask_rate", absl::StrCat(e.mask_rate()), "in [0, 1)");
  }
  if (e.input_norm() == NORM_UNSPECIFIED) {
    return Bad("encoder.input_norm", Norm_Name(e.input_norm()), "a norm (NORM_NONE for none)");
  }
  if (e.output_norm() == NORM_UNSPECIFIED || e.output_norm() == NORM_WINDOW_NORM) {
    return Bad("encoder.output_norm", Norm_Name(e.output_norm()),
               "NORM_NONE, NORM_LAYER_NORM, NORM_AVG_L1 or NORM_SIM_NORM");
  }
  CTXRL_RETURN_IF_ERROR(positive("encoder.simnorm_group", e.simnorm_group()));
  CTXRL_RETURN_IF_ERROR(positive("encoder.embedding_dim", e.embedding_dim()));
  CTXRL_RETURN_IF_ERROR(positive("encoder.lstm_hidden", e.lstm_hidden()));
  CTXRL_RETURN_IF_ERROR(positive("encoder.z_dim", e.z_dim()));
  if (e.output_norm() == NORM_SIM_NORM && e.z_dim() % e.simnorm_group() != 0) {
    return Bad("encoder.z_dim", absl::StrCat(e.z_dim()),
               absl::StrCat("a multiple of encoder.simnorm_group = ", e.simnorm_group(),
                            " (output_norm NORM_SIM_NORM)"));
  }
  if (e.input_norm() == NORM_SIM_NORM && e.embedding_dim() % e.simnorm_group() != 0) {
    return Bad("encoder.embedding_dim", absl::StrCat(e.embedding_dim()),
               absl::StrCat("a multiple of encoder.simnorm_group = ", e.simnorm_group(),
                            " (input_norm NORM_SIM_NORM)"));
  }
  if (!(e.kl_weight() >= 0)) return Bad("encoder.kl_weight", absl::StrCat(e.kl_weight()), ">= 0");
  if (!(e.learning_rate() > 0)) {
    return Bad("encoder.learning_rate", absl::StrCat(e.learning_rate()), "> 0");
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateMethodConfig(const MethodConfig& c) {
  CTXRL_RETURN_IF_ERROR(rl::ValidateSacConfig(c.sac()));
  if (c.context_scaling() == CONTEXT_SCALING_UNSPECIFIED) {
    return Bad("context_scaling", ContextScaling_Name(c.context_scaling()),
               "CONTEXT_SCALING_MIN_MAX or CONTEXT_SCALING_RAW");
  }
  if (c.adapter().bottleneck() <= 0) {
    return Bad("adapter.bottleneck", absl::StrCat(c.adapter().bottleneck()), "> 0");
  }
  for (int i = 0; i < c.adapter().hypernetwork_hidden_sizes_size(); ++i) {
    if (c.adapter().hypernetwork_hidden_sizes(i) <= 0) {
      return Bad(absl::StrCat("adapter.hypernetwork_hidden_sizes[", i, "]"),
                 absl::StrCat(c.adapter().hypernetwork_hidden_sizes(i)), "> 0");
    }
  }
  if (c.context_use() == CONTEXT_USE_UNSPECIFIED) {
    return Bad("context_use", ContextUse_Name(c.context_use()),
               "CONTEXT_USE_CONCAT or CONTEXT_USE_SHARED_HYPERNETWORK");
  }
  CTXRL_RETURN_IF_ERROR(ValidateEncoderConfig(c.encoder()));
  for (int i = 0; i < c.dynamics().hidden_sizes_size(); ++i) {
    if (c.dynamics().hidden_sizes(i) <= 0) {
      return Bad(absl::StrCat("dynamics.hidden_sizes[", i, "]"),
                 absl::StrCat(c.dynamics().hidden_sizes(i)), "> 0");
    }
  }
  if (!(c.dynamics().learning_rate() > 0)) {
    return Bad("dynamics.learning_rate", absl::StrCat(c.dynamics().learning_rate()), "> 0");
  }
  const double tau = c.dynamics().consumer_hypernetwork_tau();
  if (!(tau > 0 && tau <= 1)) {
    return Bad("dynamics.consumer_hypernetwork_tau", absl::StrCat(tau), "in (0, 1]");
  }
  return absl::OkStatus();
}

absl::StatusOr<MethodConfig> ParseMethodConfig(absl::string_view text) {
  MethodConfig config;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "MethodConfig", &config));
  CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config));
  return config;
}

std::vector<int64_t> DynamicsHiddenSizes(const DynamicsConfig& config) {
  if (config.hidden_sizes_size() == 0) return {256, 256};
  return {config.hidden_sizes().begin(), config.hidden_sizes().end()};
}

std::vector<int64_t> HypernetworkHiddenSizes(const AdapterConfig& config) {
  if (config.hypernetwork_hidden_sizes_size() == 0) return {64, 64};
  return {config.hypernetwork_hidden_sizes().begin(), config.hypernetwork_hidden_sizes().end()};
}

}  // namespace ctxrl::contextual
