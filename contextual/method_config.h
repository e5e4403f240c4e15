// File: contextual/method_config.h
//
// Validation and text format of MethodConfig (contextual/method_config.proto), the config of
// SAC with a context method inside a RunConfig (contextual/run_config.h).
//
//   CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(run_config.method()));
#ifndef CTXRL_CONTEXTUAL_METHOD_CONFIG_H_
#define CTXRL_CONTEXTUAL_METHOD_CONFIG_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/method_config.pb.h"

namespace ctxrl::contextual {

// OK if every field is in the range its comment states, its SacConfig's too (ValidateSacConfig);
// otherwise InvalidArgument naming the first offending field and its value
// ("MethodConfig.adapter.bottleneck = 0; expected > 0").
// Whether the method exists and fits the env is the registry's to say (contextual/registry.h).
absl::Status ValidateMethodConfig(const MethodConfig& config);

// Text format (unknown fields rejected, with line and column), then validation.
absl::StatusOr<MethodConfig> ParseMethodConfig(absl::string_view text);

// dynamics.hidden_sizes, or [256, 256] when empty.
std::vector<int64_t> DynamicsHiddenSizes(const DynamicsConfig& config);

// hypernetwork_hidden_sizes, or [64, 64] when empty.
std::vector<int64_t> HypernetworkHiddenSizes(const AdapterConfig& config);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_METHOD_CONFIG_H_
