// File: contextual/method_registry.h
//
// How a method joins the registry (contextual/registry.h): its own .cc declares, at namespace
// scope, a MethodRegistration with its registry name, its paper name, its column in the paper's
// Table 2 and its factory. The registration runs at static initialisation, before main(); the
// method's cc_library is `alwayslink = 1`, so that the linker keeps it although nothing refers
// to it, and is listed in //contextual/methods:all_methods. docs/adding_a_method.md walks
// through one.
//
//   // contextual/methods/concat.cc
//   absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeConcat(
//       const MethodConfig& config, const rl::MethodEnvironment& environment,
//       const std::string& paper_name) { ... }
//   const MethodRegistration kConcat("concat", "Concat", /*table_column=*/3, &MakeConcat);
//
// A method is either a context method of SAC (a ContextMethodMaker: SAC is built around it) or
// an agent of its own (an AgentMaker, as the recurrent Amago agent of rl/amago/).
#ifndef CTXRL_CONTEXTUAL_METHOD_REGISTRY_H_
#define CTXRL_CONTEXTUAL_METHOD_REGISTRY_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "contextual/method_config.pb.h"
#include "contextual/run_config.pb.h"
#include "rl/agent.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {

// Builds a context method of SAC for a run's env from a validated `config`; `paper_name` is the registration's, what the method's name() returns.
// Errors: the method's (e.g. FailedPrecondition for an aware method on an env without an
// explicit context, InvalidArgument naming a field that contradicts the env or SAC).
using ContextMethodMaker = absl::StatusOr<std::unique_ptr<rl::ContextMethod>> (*)(
    const MethodConfig& config, const rl::MethodEnvironment& environment,
    const std::string& paper_name);

// Builds the factory of an agent of its own from a validated `config` (its agent's message, e.g.
// config.amago()), its agents named `paper_name`. Errors: InvalidArgument naming the field of
// the agent's own config.
using AgentMaker = absl::StatusOr<rl::AgentFactory> (*)(const RunConfig& config,
                                                        const std::string& paper_name);

// One registered method. Exactly one of the makers is set.
struct RegisteredMethod {
  std::string name;        // what --method and RunConfig.name say: "concat", "dma_star_sh"
  std::string paper_name;  // what the paper and RunResult.method say: "Concat", "DMA*-SH"
  // The method's column in the paper's Table 2, 1-based (DR 1, Amago 2, Concat 3, DA 4, DMA 5,
  // DMA-Pearl 6, DMA* 7, DMA*-SH 8); 0 for a method the paper does not have.
  int table_column = 0;
  ContextMethodMaker make_method = nullptr;
  AgentMaker make_agent = nullptr;
};

// Registers a method when constructed; declare one per method, const, at namespace scope of
// the method's .cc. The object itself holds nothing.
// REQUIRES (CHECK-failed, naming the method): `name` non-empty, of lower-case letters, digits
// and '_' (--method is lower-cased); `paper_name` non-empty; `table_column` >= 0; `make`
// non-null; no other method registered under `name`. Registration is not thread-safe: it is
// meant for static initialisation, before main() starts threads.
class MethodRegistration {
 public:
  // A context method of SAC.
  MethodRegistration(const char* name, const char* paper_name, int table_column,
                     ContextMethodMaker make);
  // An agent of its own.
  MethodRegistration(const char* name, const char* paper_name, int table_column, AgentMaker make);

  MethodRegistration(const MethodRegistration&) = delete;
  MethodRegistration& operator=(const MethodRegistration&) = delete;
};

// The registered method `name`, or null. The pointer stays valid for the program's life.
const RegisteredMethod* FindRegisteredMethod(absl::string_view name);

// Every registered method, in the paper's Table 2 order (by table_column), then those the paper
// does not have; ties by name.
std::vector<const RegisteredMethod*> RegisteredMethods();

}  // namespace ctxrl::contextual

#endif  // CTXRL_CONTEXTUAL_METHOD_REGISTRY_H_
