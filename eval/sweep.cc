#include "eval/sweep.h"

#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/method_config.h"
#include "contextual/registry.h"
#include "envs/context_sets.h"
#include "rl/sac_config.h"

namespace ctxrl::eval {
namespace {

// "line L: " for repeated field `name` entry `index` of `sweep`, or "" without locations.
std::string Where(const google::protobuf::TextFormat::ParseInfoTree* locations,
                  const Sweep& sweep, const char* name, int index) {
  if (locations == nullptr) return "";
  const google::protobuf::FieldDescriptor* field = sweep.GetDescriptor()->FindFieldByName(name);
  const google::protobuf::TextFormat::ParseLocation at = locations->GetLocation(field, index);
  return at.line < 0 ? "" : absl::StrCat("line ", at.line + 1, ": ");
}

absl::Status Validate(const Sweep& sweep,
                      const google::protobuf::TextFormat::ParseInfoTree* locations) {
  if (sweep.envs().empty() || sweep.methods().empty() || sweep.seeds().empty()) {
    return absl::InvalidArgumentError("a sweep needs at least one env, one method and one seed");
  }
  const std::vector<std::string> envs = envs::ContextSetEnvNames();
  for (int i = 0; i < sweep.envs_size(); ++i) {
    if (std::find(envs.begin(), envs.end(), sweep.envs(i)) == envs.end()) {
      return absl::InvalidArgumentError(absl::StrCat(Where(locations, sweep, "envs", i),
                                                     "unknown env '", sweep.envs(i),
                                                     "'; known: ", absl::StrJoin(envs, ", ")));
    }
  }
  for (int i = 0; i < sweep.methods_size(); ++i) {
    const absl::StatusOr<contextual::RunConfig> preset = contextual::MethodPreset(sweep.methods(i));
    if (!preset.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(Where(locations, sweep, "methods", i), preset.status().message()));
    }
  }
  std::set<int64_t> seeds;
  for (int i = 0; i < sweep.seeds_size(); ++i) {
    if (sweep.seeds(i) < 0 || !seeds.insert(sweep.seeds(i)).second) {
      return absl::InvalidArgumentError(absl::StrCat(Where(locations, sweep, "seeds", i), "seed ",
                                                     sweep.seeds(i),
                                                     " is negative or repeated"));
    }
  }
  std::set<std::string> names;
  for (int i = 0; i < sweep.variants_size(); ++i) {
    const Variant& variant = sweep.variants(i);
    const std::string where = Where(locations, sweep, "variants", i);
    if (!names.insert(variant.name()).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, "two variants named '", variant.name(), "'"));
    }
    // a variant's values must be valid over any preset: check them over the defaults
    contextual::RunConfig merged;
    MergeOverrides(sweep.common(), &merged);
    MergeOverrides(variant.config(), &merged);
    for (const absl::Status& status : {rl::ValidateSacConfig(merged.sac()),
                                       contextual::ValidateMethodConfig(merged.method())}) {
      if (!status.ok()) {
        return absl::InvalidArgumentError(
            absl::StrCat(where, "variant '", variant.name(), "': ", status.message()));
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<Sweep> ParseSweep(absl::string_view text) {
  Sweep sweep;
  google::protobuf::TextFormat::ParseInfoTree locations;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "sweep", &sweep, &locations));
  CTXRL_RETURN_IF_ERROR(Validate(sweep, &locations));
  return sweep;
}

absl::StatusOr<std::vector<PlannedRun>> PlanSweep(const Sweep& sweep) {
  CTXRL_RETURN_IF_ERROR(Validate(sweep, nullptr));
  std::vector<Variant> variants(sweep.variants().begin(), sweep.variants().end());
  if (variants.empty()) variants.emplace_back();
  std::vector<PlannedRun> runs;
  for (const std::string& env : sweep.envs()) {
    for (const std::string& method : sweep.methods()) {
      CTXRL_ASSIGN_OR_RETURN(const contextual::RunConfig preset, contextual::MethodPreset(method));
      CTXRL_ASSIGN_OR_RETURN(const std::string paper_name, contextual::PaperName(method));
      for (int64_t seed : sweep.seeds()) {
        for (const Variant& variant : variants) {
          PlannedRun run;
          run.env = env;
          run.method = method;
          run.label = variant.name().empty() ? paper_name
                                             : absl::StrCat(paper_name, " [", variant.name(), "]");
          run.seed = seed;
          if (sweep.reference_budgets() && (env == "ball_in_cup" || env == "walker")) {
            run.overrides.mutable_sac()->set_total_steps(200000);
          }
          MergeOverrides(sweep.common(), &run.overrides);
          MergeOverrides(variant.config(), &run.overrides);
          run.overrides.mutable_method()->clear_name();  // the method is the sweep's
          run.config = preset;
          MergeOverrides(run.overrides, &run.config);
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

}  // namespace ctxrl::eval
