// Fuzzes the context strings of the CLIs (--context, --train_context; base/fuzzing.bzl):
// ParseContext, then CompleteContext (which validates) against DI, DI-friction and ODE.
// Properties: a parsed context prints back (Context::ToString) to text that parses to the same
// values, and every error has a message.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "base/check.h"
#include "envs/env.h"
#include "envs/registry.h"

namespace {

using ::ctxrl::envs::Context;

bool SameValues(const Context& a, const Context& b) {
  if (a.values.size() != b.values.size()) return false;
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (a.values[i].first != b.values[i].first) return false;
    const double x = a.values[i].second, y = b.values[i].second;
    if (std::memcmp(&x, &y, sizeof x) != 0 && !(std::isnan(x) && std::isnan(y))) return false;
  }
  return true;
}

const std::vector<std::unique_ptr<ctxrl::envs::Env>>& AllEnvs() {
  static auto& envs = *new std::vector<std::unique_ptr<ctxrl::envs::Env>>();
  if (envs.empty()) {
    for (const std::string& name : ctxrl::envs::RegisteredNames()) {
      auto env = ctxrl::envs::MakeEnv(name);
      CTXRL_CHECK(env.ok()) << name << ": " << env.status();
      envs.push_back(std::move(*env));
    }
  }
  return envs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const absl::StatusOr<Context> context = ctxrl::envs::ParseContext(text);
  if (!context.ok()) {
    CTXRL_CHECK(!context.status().message().empty()) << "an error without a message";
    return 0;
  }
  const std::string printed = context->ToString();
  const absl::StatusOr<Context> reparsed = ctxrl::envs::ParseContext(printed);
  CTXRL_CHECK(reparsed.ok()) << "'" << printed << "' (printed from '" << text
                             << "') does not parse: " << reparsed.status();
  CTXRL_CHECK(SameValues(*context, *reparsed))
      << "'" << text << "' printed as '" << printed << "' reads back other values";
  for (const auto& env : AllEnvs()) {
    const absl::StatusOr<Context> complete = ctxrl::envs::CompleteContext(env->spec(), *context);
    if (!complete.ok()) {
      CTXRL_CHECK(!complete.status().message().empty()) << "an error without a message";
    } else {
      CTXRL_CHECK_EQ(complete->values.size(), env->spec().context_parameters.size());
    }
  }
  return 0;
}
