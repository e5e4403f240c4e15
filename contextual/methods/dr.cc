// DR, domain randomisation (paper §5.2, Table 2's "DR"): SAC across the training contexts with
// no context information, rl::NoContextMethod. This file only registers it: DR has no code of
// its own in contextual/.
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "contextual/method_config.pb.h"
#include "contextual/method_registry.h"
#include "rl/context_method.h"

namespace ctxrl::contextual {
namespace {

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeDr(
    const MethodConfig& /*config*/, const rl::MethodEnvironment& /*environment*/,
    const std::string& /*paper_name*/) {
  return std::make_unique<rl::NoContextMethod>();
}

const MethodRegistration kDr("dr", "DR", /*table_column=*/1, &MakeDr);

}  // namespace
}  // namespace ctxrl::contextual
