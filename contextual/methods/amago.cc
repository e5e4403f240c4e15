// Amago (paper §5.2, Table 2's "Amago"): the recurrent baseline, an agent of its own rather than
// a context method of SAC (rl/amago/amago_agent.h), built from RunConfig.amago. Registered
// twice: at the paper's size, and reduced to fit a 2-core machine
// (contextual/presets/amago_reduced.pbtxt), which results label "Amago (reduced)". This file
// only registers them: the agent is rl/amago/'s.
#include <string>

#include "absl/status/statusor.h"
#include "base/status_macros.h"
#include "contextual/run_config.pb.h"
#include "contextual/method_registry.h"
#include "rl/agent.h"
#include "rl/amago/amago_agent.h"
#include "rl/amago/amago_config.h"

namespace ctxrl::contextual {
namespace {

absl::StatusOr<rl::AgentFactory> MakeAmago(const RunConfig& config,
                                           const std::string& paper_name) {
  CTXRL_RETURN_IF_ERROR(rl::amago::ValidateAmagoConfig(config.amago()));
  return rl::amago::AmagoAgentFactory(config.amago(), paper_name);
}

// the grid's Amago column either way: both take Table 2's column 2
const MethodRegistration kAmago("amago", "Amago", /*table_column=*/2, &MakeAmago);
const MethodRegistration kAmagoReduced("amago_reduced", "Amago (reduced)", /*table_column=*/2,
                                       &MakeAmago);

}  // namespace
}  // namespace ctxrl::contextual
