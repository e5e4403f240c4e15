#include "eval/sweep.h"

#include <set>
#include <tuple>


#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/legacy_run_config.h"
#include "contextual/run_config.h"
#include "contextual/registry.h"
#include "envs/context_sets.h"
#include "eval/legacy_sweep.pb.h"

namespace ctxrl::eval {
namespace {

constexpr int64_t kPaperTotalSteps = 100000;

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
    const std::string& name = sweep.variants(i).name();
    if (!names.insert(name).second) {
      return absl::InvalidArgumentError(absl::StrCat(Where(locations, sweep, "variants", i),
                                                     "two variants named '", name, "'"));
    }
  }
  return absl::OkStatus();
}

// What a run of `env` with `variant` changes of its method's preset: the reference budget, the
// sweep's common part, the variant.
contextual::RunConfig RunOverrides(const Sweep& sweep, const std::string& env,
                                   const Variant& variant) {
  contextual::RunConfig overrides;
  // the presets already train for the paper's 100 000 steps: only a longer budget is written
  if (sweep.reference_budgets() && ReferenceTotalSteps(env) != kPaperTotalSteps) {
    overrides.mutable_schedule()->set_total_steps(ReferenceTotalSteps(env));
  }
  MergeOverrides(sweep.common(), &overrides);
  MergeOverrides(variant.config(), &overrides);
  overrides.clear_name();  // the method is the sweep's
  return overrides;
}

// The variants of `sweep`, or one unnamed variant that changes nothing.
std::vector<Variant> Variants(const Sweep& sweep) {
  std::vector<Variant> variants(sweep.variants().begin(), sweep.variants().end());
  if (variants.empty()) variants.emplace_back();
  return variants;
}

// Every run's config (preset + overrides) must validate: the error names the variant's line,
// or the common part's when the sweep has no variants.
absl::Status ValidateRunConfigs(const Sweep& sweep,
                                const google::protobuf::TextFormat::ParseInfoTree* locations) {
  const std::vector<Variant> variants = Variants(sweep);
  for (const std::string& method : sweep.methods()) {
    CTXRL_ASSIGN_OR_RETURN(const contextual::RunConfig preset, contextual::MethodPreset(method));
    for (const std::string& env : sweep.envs()) {
      for (int i = 0; i < static_cast<int>(variants.size()); ++i) {
        contextual::RunConfig config = preset;
        MergeOverrides(RunOverrides(sweep, env, variants[i]), &config);
        // the registry checks the agent too: a variant's `method { }` over amago is refused
        const absl::Status status = contextual::MakeAgentFactory(config).status();
        if (!status.ok()) {
          const std::string where =
              sweep.variants().empty()
                  ? absl::StrCat(Where(locations, sweep, "common", -1), "common config")
                  : absl::StrCat(Where(locations, sweep, "variants", i), "variant '",
                                 variants[i].name(), "'");
          return absl::InvalidArgumentError(absl::StrCat(where, " over the ", method,
                                                         " preset on ", env, ": ",
                                                         status.message()));
        }
      }
    }
  }
  return absl::OkStatus();
}

// `legacy` with each of its configs converted (contextual/legacy_run_config.h); the locations of
// its entries are the same.
absl::StatusOr<Sweep> ConvertLegacySweep(const LegacySweep& legacy) {
  Sweep sweep;
  sweep.mutable_envs()->CopyFrom(legacy.envs());
  sweep.mutable_methods()->CopyFrom(legacy.methods());
  sweep.mutable_seeds()->CopyFrom(legacy.seeds());
  if (legacy.has_reference_budgets()) sweep.set_reference_budgets(legacy.reference_budgets());
  if (legacy.has_common()) {
    CTXRL_ASSIGN_OR_RETURN(*sweep.mutable_common(),
                           contextual::ConvertLegacyRunConfig(legacy.common()));
  }
  for (const LegacyVariant& old : legacy.variants()) {
    Variant* variant = sweep.add_variants();
    if (old.has_name()) variant->set_name(old.name());
    if (old.has_config()) {
      CTXRL_ASSIGN_OR_RETURN(*variant->mutable_config(),
                             contextual::ConvertLegacyRunConfig(old.config()));
    }
  }
  return sweep;
}

}  // namespace

int64_t ReferenceTotalSteps(absl::string_view env) {
  if (env == "walker2d" || env == "hopper") return 500000;  // the later release's Gymnasium tasks
  const bool longer = env == "ball_in_cup" || env == "walker" || env == "reacher_easy" ||
                      env == "reacher_hard" || env == "cheetah_run";
  return longer ? 200000 : kPaperTotalSteps;
}

absl::StatusOr<Sweep> ParseSweep(absl::string_view text) {
  Sweep sweep;
  google::protobuf::TextFormat::ParseInfoTree locations;
  const absl::Status current = ParseTextProto(text, "sweep", &sweep, &locations);
  if (!current.ok()) {
    // a sweep written before the run config was split (contextual/run_config.h)
    LegacySweep legacy;
    if (!ParseTextProto(text, "sweep", &legacy, &locations).ok()) {
      const std::string hint = contextual::MovedFieldHint(current.message());
      if (hint.empty()) return current;
      return absl::InvalidArgumentError(absl::StrCat(current.message(), " ", hint));
    }
    CTXRL_ASSIGN_OR_RETURN(sweep, ConvertLegacySweep(legacy));
  }
  CTXRL_RETURN_IF_ERROR(Validate(sweep, &locations));
  CTXRL_RETURN_IF_ERROR(ValidateRunConfigs(sweep, &locations));
  return sweep;
}

absl::StatusOr<std::vector<PlannedRun>> PlanSweep(const Sweep& sweep) {
  CTXRL_RETURN_IF_ERROR(Validate(sweep, nullptr));
  CTXRL_RETURN_IF_ERROR(ValidateRunConfigs(sweep, nullptr));
  const std::vector<Variant> variants = Variants(sweep);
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
          run.overrides = RunOverrides(sweep, env, variant);
          run.config = preset;
          MergeOverrides(run.overrides, &run.config);
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

std::vector<PlannedRun> MissingRuns(const std::vector<PlannedRun>& planned,
                                    const std::vector<results::RunResult>& complete) {
  std::set<std::tuple<std::string, std::string, int64_t>> present;
  for (const results::RunResult& run : complete) {
    present.insert({run.env(), run.method(), run.seed()});
  }
  std::vector<PlannedRun> missing;
  for (const PlannedRun& run : planned) {
    if (!present.count({run.env, run.label, run.seed})) missing.push_back(run);
  }
  return missing;
}

std::string MissingRunsReport(const std::vector<PlannedRun>& missing, size_t planned) {
  if (missing.empty()) return absl::StrCat("all ", planned, " runs of the sweep are here\n");
  std::string report =
      absl::StrCat(missing.size(), " of ", planned, " runs of the sweep are missing:\n");
  for (const PlannedRun& run : missing) {
    absl::StrAppend(&report, "  ", run.env, " / ", run.label, " / seed ", run.seed, "\n");
  }
  return report;
}

}  // namespace ctxrl::eval
