// Prints an environment's context sets (train, eval_in, eval_out; 20 instances each).
//
//   bazel run //envs:print_context_sets -- --env=di
//   bazel run //envs:print_context_sets -- --env=walker --set=eval_out
#include <cstdio>
#include <iterator>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_join.h"
#include "base/command_line.h"
#include "base/status_macros.h"
#include "envs/context_sets.h"
#include "envs/env.h"

ABSL_FLAG(std::string, env, "di",
          "environment: ball_in_cup, cartpole, cheetah_run, di, di_friction, hopper, ode, "
          "reacher_easy, reacher_hard, walker or walker2d");
ABSL_FLAG(std::string, set, "all", "'train', 'eval_in', 'eval_out' or 'all'");
ABSL_FLAG(int, instances, 20, "instances per set");

namespace ctxrl::envs {
namespace {

absl::Status Run() {
  const std::string env = absl::GetFlag(FLAGS_env);
  const std::string set = absl::GetFlag(FLAGS_set);
  std::vector<ContextSetKind> kinds;
  if (set == "all") {
    kinds.assign(std::begin(kAllContextSetKinds), std::end(kAllContextSetKinds));
  } else {
    CTXRL_ASSIGN_OR_RETURN(ContextSetKind kind, ParseContextSetKind(set));
    kinds.push_back(kind);
  }
  CTXRL_ASSIGN_OR_RETURN(std::vector<ContextRange> ranges, ContextRanges(env));
  for (const ContextRange& r : ranges) {
    if (r.listed_values.empty()) {
      std::printf("%s: default %g, train [%g, %g], eval_out [%g, %g]\n", r.name.c_str(),
                  r.default_value, r.train_min, r.train_max, r.out_min, r.out_max);
    } else {
      std::printf("%s: default %g, values {%s}\n", r.name.c_str(), r.default_value,
                  absl::StrJoin(r.listed_values, ", ").c_str());
    }
  }
  for (ContextSetKind kind : kinds) {
    CTXRL_ASSIGN_OR_RETURN(std::vector<Context> contexts,
                           MakeContextSet(env, kind, absl::GetFlag(FLAGS_instances)));
    std::printf("\n%s %s (%zu instances)\n", env.c_str(), ContextSetKindName(kind),
                contexts.size());
    for (size_t i = 0; i < contexts.size(); ++i) {
      std::printf("  %2zu  %s\n", i, contexts[i].ToString().c_str());
    }
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::envs

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "print_context_sets",
                        "prints an env's context ranges and its train, eval_in and eval_out "
                        "context sets; usage: print_context_sets [--env=di] [--set=eval_out]",
                        ctxrl::envs::Run);
}
