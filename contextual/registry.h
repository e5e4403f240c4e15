// File: contextual/registry.h
//
// The context methods by name (docs/methods.md). Each has a preset,
// contextual/presets/<name>.pbtxt (a RunConfig: its MethodConfig and every SacConfig value it
// changes), built into the binary; and a factory that builds it for a run's env.
//
//   CTXRL_ASSIGN_OR_RETURN(RunConfig preset, MethodPreset("da"));
//   CTXRL_ASSIGN_OR_RETURN(rl::MethodFactory make, MakeMethodFactory(preset.method()));
//   options.make_method = make;   // rl::TrainerOptions
#ifndef CTXRL_CONTEXTUAL_REGISTRY_H_
#define CTXRL_CONTEXTUAL_REGISTRY_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/method_config.pb.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

// The registered names, in the paper's Table 2 order: dr, concat, da, dma, dma_pearl,
// dma_star, dma_star_sh.
std::vector<std::string> KnownMethods();

// The name the paper and the RunResult use ("DR", "Concat", "DA", "DMA*-SH"); NotFound as
// below.
absl::StatusOr<std::string> PaperName(absl::string_view name);

// The preset of method `name`, parsed and validated. NotFound "unknown method '<name>'; known:
// dr, concat, …" for an unregistered name.
absl::StatusOr<RunConfig> MethodPreset(absl::string_view name);

// A factory for method `config.name()`, built with `config` once the run's env is known (its
// errors: the method's, e.g. FailedPrecondition for an aware method on an env without an
// explicit context). NotFound as MethodPreset for an unregistered name; ValidateMethodConfig's
// errors.
absl::StatusOr<rl::MethodFactory> MakeMethodFactory(const MethodConfig& config);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_REGISTRY_H_
