// File: contextual/registry.h
//
// The methods by name (docs/methods.md): SAC with each context method, and the recurrent Amago
// baseline, an agent of its own (rl/amago/). Each method registers itself in its own .cc
// (contextual/method_registry.h; docs/adding_a_method.md) and has a preset,
// contextual/presets/<name>.pbtxt (a RunConfig: its name, its agent's config and every value of
// the schedule it changes), built into the binary. This library links every method of
// //contextual/methods:all_methods.
//
//   CTXRL_ASSIGN_OR_RETURN(RunConfig preset, MethodPreset("amago"));
//   CTXRL_ASSIGN_OR_RETURN(rl::AgentFactory make, MakeAgentFactory(preset));
//   options.make_agent = make;   // rl::TrainerOptions
#ifndef CTXRL_CONTEXTUAL_REGISTRY_H_
#define CTXRL_CONTEXTUAL_REGISTRY_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/method_config.pb.h"
#include "contextual/run_config.pb.h"
#include "rl/agent.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

// The registered context methods of SAC, in the paper's Table 2 order, then any the paper does
// not have by name: dr, concat, da, dma, dma_pearl, dma_star, dma_star_sh (what the method
// contract covers).
std::vector<std::string> KnownMethods();

// Every name --method accepts: KnownMethods(), then the registered agents of their own in the
// same order: amago and amago_reduced (the same agent, reduced to fit a 2-core machine).
std::vector<std::string> KnownAgents();

// KnownAgents() joined by ", ", as the unknown-name errors and --method's help list them.
std::string KnownAgentsList();

// The name the paper and the RunResult use ("DR", "Concat", "DA", "DMA*-SH", "Amago", "Amago
// (reduced)"); NotFound as below.
absl::StatusOr<std::string> PaperName(absl::string_view name);

// The preset of method `name` (any of KnownAgents()), parsed and validated. NotFound "unknown
// method '<name>'; known: dr, concat, …, amago" for an unregistered name; NotFound naming the
// file for a registered method whose contextual/presets/<name>.pbtxt is not built in;
// InternalError naming the file for a preset that does not parse.
absl::StatusOr<RunConfig> MethodPreset(absl::string_view name);

// A factory for context method `name` with `config`, built once the run's env is known (its
// errors: the method's, e.g. FailedPrecondition for an aware method on an env without an
// explicit context). NotFound as MethodPreset for an unregistered name; InvalidArgument for
// an agent of its own such as amago (not a context method: MakeAgentFactory builds it);
// ValidateMethodConfig's errors.
absl::StatusOr<rl::MethodFactory> MakeMethodFactory(absl::string_view name,
                                                    const MethodConfig& config);

// A factory for the whole agent of method `config.name()`: SAC with `config.method().sac()`
// around MakeMethodFactory's method for the context methods, the registered agent for an agent
// of its own (amago: the Amago agent of rl/amago/amago_agent.h with `config.amago()`).
// InvalidArgument when the config holds the other kind of agent (`amago { }` for a context
// method, `method { }` for amago); NotFound as MakeMethodFactory; ValidateRunConfig's errors;
// the agent maker's.
absl::StatusOr<rl::AgentFactory> MakeAgentFactory(const RunConfig& config);

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_REGISTRY_H_
