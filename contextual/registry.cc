#include "contextual/registry.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "contextual/method_config.h"
#include "contextual/method_registry.h"
#include "contextual/run_config.h"
#include "rl/sac_agent.h"

namespace ctxrl::contextual {
namespace {

struct PresetText {
  const char* name;
  const char* text;
};

// contextual/presets/*.pbtxt, embedded at build time (the BUILD's embedded_presets genrule)
constexpr PresetText kPresetTexts[] = {
#include "contextual/embedded_presets.inc"
};

absl::Status Unknown(absl::string_view name) {
  return absl::NotFoundError(
      absl::StrCat("unknown method '", name, "'; known: ", KnownAgentsList()));
}

absl::StatusOr<const RegisteredMethod*> Find(absl::string_view name) {
  const RegisteredMethod* method = FindRegisteredMethod(name);
  if (method == nullptr) return Unknown(name);
  return method;
}

}  // namespace

std::vector<std::string> KnownMethods() {
  std::vector<std::string> names;
  for (const RegisteredMethod* method : RegisteredMethods()) {
    if (method->make_method != nullptr) names.push_back(method->name);
  }
  return names;
}

std::vector<std::string> KnownAgents() {
  std::vector<std::string> names = KnownMethods();
  for (const RegisteredMethod* method : RegisteredMethods()) {
    if (method->make_agent != nullptr) names.push_back(method->name);
  }
  return names;
}

std::string KnownAgentsList() { return absl::StrJoin(KnownAgents(), ", "); }

absl::StatusOr<std::string> PaperName(absl::string_view name) {
  CTXRL_ASSIGN_OR_RETURN(const RegisteredMethod* method, Find(name));
  return method->paper_name;
}

absl::StatusOr<RunConfig> MethodPreset(absl::string_view name) {
  CTXRL_RETURN_IF_ERROR(Find(name).status());
  for (const PresetText& preset : kPresetTexts) {
    if (name != preset.name) continue;
    absl::StatusOr<RunConfig> config = ParseRunConfig(preset.text);
    if (!config.ok()) {
      return absl::InternalError(absl::StrCat("preset of method '", name, "' (contextual/presets/",
                                              name, ".pbtxt): ", config.status().message()));
    }
    return config;
  }
  return absl::NotFoundError(absl::StrCat("method '", name, "' has no preset: contextual/presets/",
                                          name, ".pbtxt is not built in"));
}

absl::StatusOr<rl::MethodFactory> MakeMethodFactory(absl::string_view name,
                                                    const MethodConfig& config) {
  CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config));
  CTXRL_ASSIGN_OR_RETURN(const RegisteredMethod* method, Find(name));
  if (method->make_method == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat(
        "method '", name,
        "' is an agent of its own, not a context method of SAC; build it with MakeAgentFactory"));
  }
  const ContextMethodMaker make = method->make_method;
  const std::string paper_name = method->paper_name;
  return rl::MethodFactory([config, make, paper_name](const rl::MethodEnvironment& environment) {
    return make(config, environment, paper_name);
  });
}

absl::StatusOr<rl::AgentFactory> MakeAgentFactory(const RunConfig& config) {
  CTXRL_ASSIGN_OR_RETURN(const RegisteredMethod* method, Find(config.name()));
  CTXRL_RETURN_IF_ERROR(ValidateRunConfig(config));
  if (method->make_agent != nullptr) {
    if (config.has_method()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "method '", config.name(), "' is an agent of its own, not SAC with a context method: "
          "its config is the agent's own (`amago { ... }` for Amago), not `method { ... }`"));
    }
    return method->make_agent(config, method->paper_name);
  }
  if (config.has_amago()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "method '", config.name(), "' is SAC with a context method: its config is "
        "`method { ... }`, not `amago { ... }`"));
  }
  CTXRL_ASSIGN_OR_RETURN(rl::MethodFactory make_method,
                         MakeMethodFactory(config.name(), config.method()));
  return rl::SacAgentFactory(config.method().sac(), std::move(make_method));
}

}  // namespace ctxrl::contextual
