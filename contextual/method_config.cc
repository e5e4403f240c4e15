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

}  // namespace

absl::Status ValidateMethodConfig(const MethodConfig& c) {
  if (c.name().empty()) return Bad("name", "\"\"", "a method name");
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
  return absl::OkStatus();
}

absl::StatusOr<MethodConfig> ParseMethodConfig(absl::string_view text) {
  MethodConfig config;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "MethodConfig", &config));
  CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config));
  return config;
}

absl::StatusOr<RunConfig> ParseRunConfig(absl::string_view text) {
  RunConfig config;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "RunConfig", &config));
  CTXRL_RETURN_IF_ERROR(rl::ValidateSacConfig(config.sac()));
  CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config.method()));
  return config;
}

std::vector<int64_t> HypernetworkHiddenSizes(const AdapterConfig& config) {
  if (config.hypernetwork_hidden_sizes_size() == 0) return {64, 64};
  return {config.hypernetwork_hidden_sizes().begin(), config.hypernetwork_hidden_sizes().end()};
}

}  // namespace ctxrl::contextual
