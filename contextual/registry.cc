#include "contextual/registry.h"

#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "contextual/method_config.h"
#include "contextual/methods/concat.h"
#include "contextual/methods/decision_adapter.h"
#include "contextual/methods/inferred_context.h"
#include "rl/amago/amago_agent.h"
#include "rl/amago/amago_config.h"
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

using MakeFn = absl::StatusOr<std::unique_ptr<rl::ContextMethod>> (*)(
    const MethodConfig&, const rl::MethodEnvironment&);

template <typename Method>
absl::StatusOr<std::unique_ptr<rl::ContextMethod>> Make(const MethodConfig& config,
                                                        const rl::MethodEnvironment& environment) {
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Method> method, Method::Create(config, environment));
  return std::unique_ptr<rl::ContextMethod>(std::move(method));
}

// The inferred-context family: one class, named by its preset
template <const char* kPaperName>
absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeInferred(
    const MethodConfig& config, const rl::MethodEnvironment& environment) {
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<InferredContextMethod> method,
                         InferredContextMethod::Create(config, environment, kPaperName));
  return std::unique_ptr<rl::ContextMethod>(std::move(method));
}
constexpr char kDma[] = "DMA";
constexpr char kDmaPearl[] = "DMA-Pearl";
constexpr char kDmaStar[] = "DMA*";
constexpr char kDmaStarSh[] = "DMA*-SH";

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeDr(const MethodConfig&,
                                                          const rl::MethodEnvironment&) {
  return std::unique_ptr<rl::ContextMethod>(std::make_unique<rl::NoContextMethod>());
}

struct Registered {
  const char* name;
  const char* paper_name;
  MakeFn make;
};

// Table 2's order
constexpr Registered kMethods[] = {
    {"dr", "DR", &MakeDr},
    {"concat", "Concat", &Make<ConcatMethod>},
    {"da", "DA", &Make<DecisionAdapterMethod>},
    {"dma", kDma, &MakeInferred<kDma>},
    {"dma_pearl", kDmaPearl, &MakeInferred<kDmaPearl>},
    {"dma_star", kDmaStar, &MakeInferred<kDmaStar>},
    {"dma_star_sh", kDmaStarSh, &MakeInferred<kDmaStarSh>},
};

// The methods that are agents of their own rather than context methods of SAC: the Amago agent
// at the paper's size, and reduced to fit a 2-core machine (contextual/presets/amago_reduced.pbtxt)
struct RegisteredAgent {
  const char* name;
  const char* paper_name;
};
constexpr RegisteredAgent kAmagoAgents[] = {
    {"amago", "Amago"},
    {"amago_reduced", "Amago (reduced)"},
};

bool IsAmago(absl::string_view name) {
  for (const RegisteredAgent& agent : kAmagoAgents) {
    if (name == agent.name) return true;
  }
  return false;
}

absl::Status Unknown(absl::string_view name) {
  return absl::NotFoundError(
      absl::StrCat("unknown method '", name, "'; known: ", absl::StrJoin(KnownAgents(), ", ")));
}

}  // namespace

std::vector<std::string> KnownMethods() {
  std::vector<std::string> names;
  for (const Registered& method : kMethods) names.emplace_back(method.name);
  return names;
}

std::vector<std::string> KnownAgents() {
  std::vector<std::string> names = KnownMethods();
  for (const RegisteredAgent& agent : kAmagoAgents) names.emplace_back(agent.name);
  return names;
}

absl::StatusOr<std::string> PaperName(absl::string_view name) {
  for (const Registered& method : kMethods) {
    if (name == method.name) return std::string(method.paper_name);
  }
  for (const RegisteredAgent& agent : kAmagoAgents) {
    if (name == agent.name) return std::string(agent.paper_name);
  }
  return Unknown(name);
}

absl::StatusOr<RunConfig> MethodPreset(absl::string_view name) {
  for (const PresetText& preset : kPresetTexts) {
    if (name != preset.name) continue;
    absl::StatusOr<RunConfig> config = ParseRunConfig(preset.text);
    if (!config.ok()) {
      return absl::InternalError(absl::StrCat("preset of method '", name, "' (contextual/presets/",
                                              name, ".pbtxt): ", config.status().message()));
    }
    return config;
  }
  return Unknown(name);
}

absl::StatusOr<rl::MethodFactory> MakeMethodFactory(const MethodConfig& config) {
  CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config));
  if (IsAmago(config.name())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "method '", config.name(),
        "' is an agent of its own, not a context method of SAC; build it with MakeAgentFactory"));
  }
  for (const Registered& method : kMethods) {
    if (config.name() != method.name) continue;
    const MakeFn make = method.make;
    return rl::MethodFactory([config, make](const rl::MethodEnvironment& environment) {
      return make(config, environment);
    });
  }
  return Unknown(config.name());
}

absl::StatusOr<rl::AgentFactory> MakeAgentFactory(const MethodConfig& config) {
  if (IsAmago(config.name())) {
    CTXRL_RETURN_IF_ERROR(ValidateMethodConfig(config));
    CTXRL_RETURN_IF_ERROR(rl::amago::ValidateAmagoConfig(config.amago()));
    CTXRL_ASSIGN_OR_RETURN(std::string paper_name, PaperName(config.name()));
    return rl::amago::AmagoAgentFactory(config.amago(), paper_name);
  }
  CTXRL_ASSIGN_OR_RETURN(rl::MethodFactory make_method, MakeMethodFactory(config));
  return rl::SacAgentFactory(std::move(make_method));
}

}  // namespace ctxrl::contextual
