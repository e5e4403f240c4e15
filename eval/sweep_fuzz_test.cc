// Fuzzes the sweep spec of //eval:experiment (base/fuzzing.bzl): ParseSweep, then PlanSweep.
// Properties: every error has a message; a sweep that parses plans without error, into runs
// whose configs validate.
#include <cstdint>
#include <string>
#include <vector>

#include "base/check.h"
#include "contextual/registry.h"
#include "eval/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<ctxrl::eval::Sweep> sweep = ctxrl::eval::ParseSweep(text);
  if (!sweep.ok()) {
    CTXRL_CHECK(!sweep.status().message().empty()) << "an error without a message";
    return 0;
  }
  const absl::StatusOr<std::vector<ctxrl::eval::PlannedRun>> runs = ctxrl::eval::PlanSweep(*sweep);
  CTXRL_CHECK(runs.ok()) << "a sweep that parses does not plan: " << runs.status();
  for (const ctxrl::eval::PlannedRun& run : *runs) {
    CTXRL_CHECK(ctxrl::contextual::MakeAgentFactory(run.config).ok());
  }
  return 0;
}
