#include "eval/report_config.h"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"
#include "absl/types/span.h"
#include "base/text_proto.h"
#include "contextual/run_config.h"
#include "contextual/run_config.pb.h"
#include "eval/report_table.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "google/protobuf/text_format.h"
#include "results/results.pb.h"

namespace ctxrl::eval {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// The parts of a RunConfig whose fields are the settings table's rows: the SAC learner's by
// their own names, the schedule's and the evaluation's prefixed. The budget is reported on its
// own, and the execution fields never change a run's numbers (contextual::RunConfigKey drops
// them too).
struct SettingsPart {
  const Message* (*get)(const contextual::RunConfig& config);
  const char* prefix;
};
constexpr SettingsPart kSettingsParts[] = {
    {[](const contextual::RunConfig& c) -> const Message* { return &c.method().sac(); }, ""},
    {[](const contextual::RunConfig& c) -> const Message* { return &c.schedule(); }, "schedule."},
    {[](const contextual::RunConfig& c) -> const Message* { return &c.evaluation(); },
     "evaluation."},
};

const std::set<std::string>& BudgetPaths() {
  static const auto* paths = new std::set<std::string>{
      "schedule.learning_starts", "schedule.total_steps", "evaluation.every",
      "evaluation.episodes"};
  return *paths;
}

std::string ValueText(const Message& message, const FieldDescriptor* field) {
  const google::protobuf::Reflection* reflection = message.GetReflection();
  std::string text;
  if (field->is_repeated()) {
    std::vector<std::string> items;
    for (int i = 0; i < reflection->FieldSize(message, field); ++i) {
      std::string item;
      google::protobuf::TextFormat::PrintFieldValueToString(message, field, i, &item);
      items.push_back(item);
    }
    return absl::StrCat("[", absl::StrJoin(items, ", "), "]");
  }
  // a field without a declared default means something of its own when unset
  // (target_entropy: -action_dim)
  if (!field->has_default_value() && !reflection->HasField(message, field) &&
      field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
    return "(unset)";
  }
  google::protobuf::TextFormat::PrintFieldValueToString(message, field, -1, &text);
  return text;
}

// The set fields of `message` (recursively) whose value is not their default, by path.
void NonDefaultFields(const Message& message, const std::string& prefix,
                      std::map<std::string, std::string>& out) {
  std::vector<const FieldDescriptor*> fields;
  message.GetReflection()->ListFields(message, &fields);
  const std::unique_ptr<Message> blank(message.New());
  for (const FieldDescriptor* field : fields) {
    if (prefix.empty() && field->name() == "sac") continue;  // the settings table's
    const std::string path = absl::StrCat(prefix, field->name());
    if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE && !field->is_repeated()) {
      NonDefaultFields(message.GetReflection()->GetMessage(message, field), path + ".", out);
      continue;
    }
    const std::string value = ValueText(message, field);
    if (value != ValueText(*blank, field)) out[path] = value;
  }
}

RunSetup ReadSetup(const results::RunResult& run) {
  RunSetup setup;
  setup.env = run.env();
  setup.method = run.method();
  setup.seed = run.seed();
  setup.config_key = contextual::RunConfigKey(run.config_text());
  if (run.config_text().empty()) {
    setup.parse_error = "config_text is empty";
    return setup;
  }
  // any format (contextual/run_config.h): older runs' texts are converted
  const absl::StatusOr<contextual::RunConfig> config = contextual::ReadRunConfig(run.config_text());
  if (!config.ok()) {
    setup.parse_error = std::string(config.status().message());
    return setup;
  }
  setup.parsed_as = "contextual.RunConfig";
  setup.method_name = config->name();
  NonDefaultFields(config->method(), "", setup.method_fields);
  NonDefaultFields(config->amago(), "amago.", setup.method_fields);
  setup.budget = {config->schedule().learning_starts(), config->schedule().total_steps(),
                  config->evaluation().every(), config->evaluation().episodes()};
  for (const SettingsPart& part : kSettingsParts) {
    const Message& message = *part.get(*config);
    const google::protobuf::Descriptor* descriptor = message.GetDescriptor();
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const FieldDescriptor* field = descriptor->field(i);
      const std::string path = absl::StrCat(part.prefix, field->name());
      if (BudgetPaths().count(path) == 0) setup.sac[path] = ValueText(message, field);
    }
  }
  return setup;
}

// Everything but the budget, for comparing two runs' configurations.
std::map<std::string, std::string> AllSettings(const RunSetup& run) {
  std::map<std::string, std::string> all = run.sac;
  all["method.name"] = run.method_name;
  for (const auto& [path, value] : run.method_fields) all["method." + path] = value;
  return all;
}

std::string JoinValues(const std::set<std::string>& values) {
  return values.empty() ? "–" : absl::StrJoin(values, " / ");
}

std::string Plural(size_t n, const char* one, const char* many) {
  return absl::StrCat(n, " ", n == 1 ? one : many);
}

// The fields on which `groups` of runs differ, with each group's values.
std::string DescribeGroups(
    const std::vector<std::vector<const RunSetup*>>& groups,
    const std::function<std::map<std::string, std::string>(const RunSetup&)>& fields,
    const std::function<std::string(const std::vector<const RunSetup*>&)>& name_group) {
  std::vector<std::map<std::string, std::string>> maps;
  std::set<std::string> keys;
  for (const auto& group : groups) {
    maps.push_back(fields(*group.front()));
    for (const auto& [key, value] : maps.back()) keys.insert(key);
  }
  std::vector<std::string> differing;
  for (const std::string& key : keys) {
    std::set<std::string> values;
    for (const auto& map : maps) {
      auto it = map.find(key);
      values.insert(it == map.end() ? "(default)" : it->second);
    }
    if (values.size() > 1) differing.push_back(key);
  }
  std::vector<std::string> parts;
  for (size_t g = 0; g < groups.size(); ++g) {
    std::vector<std::string> values;
    for (const std::string& key : differing) {
      auto it = maps[g].find(key);
      values.push_back(absl::StrCat(key, " ", it == maps[g].end() ? "(default)" : it->second));
    }
    parts.push_back(absl::StrCat(absl::StrJoin(values, ", "), " (", name_group(groups[g]), ")"));
  }
  return absl::StrJoin(parts, " against ");
}

std::map<std::string, std::string> BudgetFields(const RunSetup& run) {
  return {{"learning_starts", absl::StrCat(run.budget.learning_starts)},
          {"total_steps", absl::StrCat(run.budget.total_steps)},
          {"eval_every", absl::StrCat(run.budget.eval_every)},
          {"eval_episodes", absl::StrCat(run.budget.eval_episodes)}};
}

void AddWarnings(ReportSetup& setup) {
  std::vector<const RunSetup*> unparsed;
  for (const RunSetup& run : setup.runs) {
    if (run.parsed_as.empty()) unparsed.push_back(&run);
  }
  if (!unparsed.empty()) {
    setup.warnings.push_back(
        absl::StrCat("the configs of ", Plural(unparsed.size(), "run do", "runs do"),
                     " not parse as a contextual.RunConfig (", unparsed.front()->parse_error,
                     "), so their budget and settings are unknown: ", RunsText(unparsed)));
  }
  for (const std::string& env : setup.envs) {
    std::map<RunBudget, std::vector<const RunSetup*>> by_budget;
    for (const RunSetup& run : setup.runs) {
      if (run.env == env && !run.parsed_as.empty()) by_budget[run.budget].push_back(&run);
    }
    if (by_budget.size() < 2) continue;
    std::vector<std::vector<const RunSetup*>> groups;
    for (const auto& [budget, runs] : by_budget) groups.push_back(runs);
    setup.warnings.push_back(absl::StrCat(
        "runs on ", env, " differ in budget, and Table 2's ", env, " row and the IQM's ", env,
        " column set them side by side: ", DescribeGroups(groups, BudgetFields, RunsText)));
  }
  for (const std::string& env : setup.envs) {
    for (const std::string& method : setup.methods) {
      std::map<std::string, std::vector<const RunSetup*>> by_config;
      for (const RunSetup& run : setup.runs) {
        if (run.env == env && run.method == method) by_config[run.config_key].push_back(&run);
      }
      if (by_config.size() < 2) continue;
      std::vector<std::vector<const RunSetup*>> groups;
      bool all_parsed = true;
      std::set<std::map<std::string, std::string>> distinct;
      for (const auto& [key, runs] : by_config) {
        groups.push_back(runs);
        all_parsed = all_parsed && !runs.front()->parsed_as.empty();
        distinct.insert(AllSettings(*runs.front()));
      }
      // configs that differ in the budget alone are the budget warning's
      if (all_parsed && distinct.size() < 2) continue;
      std::sort(groups.begin(), groups.end(),
                [](const auto& a, const auto& b) { return a.front()->seed < b.front()->seed; });
      auto seeds = [](const std::vector<const RunSetup*>& runs) {
        std::vector<int64_t> s;
        for (const RunSetup* run : runs) s.push_back(run->seed);
        return absl::StrCat(s.size() == 1 ? "seed " : "seeds ", SeedsText(s));
      };
      std::string detail;
      if (all_parsed) {
        detail = DescribeGroups(groups, AllSettings, seeds);
      } else {
        std::vector<std::string> parts;
        for (const auto& group : groups) parts.push_back(seeds(group));
        detail = absl::StrCat("config texts differ between ", absl::StrJoin(parts, "; "));
      }
      setup.warnings.push_back(absl::StrCat(
          "runs of ", env, " / ", method, " differ in configuration beyond the budget: ", detail));
    }
  }
}

}  // namespace

std::string BudgetText(const RunBudget& budget) {
  return absl::StrCat("learning_starts ", budget.learning_starts, ", total_steps ",
                      budget.total_steps, ", eval_every ", budget.eval_every, ", eval_episodes ",
                      budget.eval_episodes);
}

ReportSetup DescribeSetup(absl::Span<const results::RunResult> runs,
                          const std::vector<std::string>& envs,
                          const std::vector<std::string>& methods) {
  ReportSetup setup;
  setup.envs = envs;
  setup.methods = methods;
  auto rank = [](const std::vector<std::string>& order, const std::string& name) {
    return std::find(order.begin(), order.end(), name) - order.begin();
  };
  for (const results::RunResult& run : runs) setup.runs.push_back(ReadSetup(run));
  std::sort(setup.runs.begin(), setup.runs.end(), [&](const RunSetup& a, const RunSetup& b) {
    return std::make_tuple(rank(envs, a.env), rank(methods, a.method), a.seed) <
           std::make_tuple(rank(envs, b.env), rank(methods, b.method), b.seed);
  });

  // SAC and schedule settings: per method, the values its runs use
  for (const SettingsPart& part : kSettingsParts) {
  const Message& defaults = *part.get(contextual::RunConfig::default_instance());
  const google::protobuf::Descriptor* descriptor = defaults.GetDescriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    const std::string path = absl::StrCat(part.prefix, field->name());
    if (BudgetPaths().count(path) > 0) continue;
    SettingRow row;
    row.field = path;
    row.default_value = ValueText(defaults, field);
    bool away_from_default = false;
    for (const std::string& method : methods) {
      std::set<std::string> values;
      for (const RunSetup& run : setup.runs) {
        if (run.method == method && !run.parsed_as.empty()) values.insert(run.sac.at(row.field));
      }
      away_from_default = away_from_default || values.size() > 1 ||
                          (values.size() == 1 && *values.begin() != row.default_value);
      row.values.push_back(JoinValues(values));
    }
    if (away_from_default) setup.settings.push_back(std::move(row));
  }
  }

  // method parts: name and the fields away from their defaults
  for (const std::string& method : methods) {
    std::set<std::string> names;
    std::map<std::string, std::set<std::string>> fields;
    std::vector<const RunSetup*> parsed;
    for (const RunSetup& run : setup.runs) {
      if (run.method != method || run.parsed_as.empty()) continue;
      parsed.push_back(&run);
      names.insert(run.method_name.empty() ? "(no method part)" : run.method_name);
      for (const auto& [path, value] : run.method_fields) fields[path].insert(value);
    }
    if (parsed.empty()) {
      setup.method_settings.push_back("–");
      continue;
    }
    std::vector<std::string> parts;
    for (auto& [path, values] : fields) {
      // a run without the field runs its default
      for (const RunSetup* run : parsed) {
        if (run->method_fields.count(path) == 0) values.insert("(default)");
      }
      parts.push_back(absl::StrCat(path, " ", JoinValues(values)));
    }
    setup.method_settings.push_back(
        parts.empty() ? JoinValues(names)
                      : absl::StrCat(JoinValues(names), ": ", absl::StrJoin(parts, ", ")));
  }
  AddWarnings(setup);
  return setup;
}

std::string SeedsText(std::vector<int64_t> seeds) {
  std::sort(seeds.begin(), seeds.end());
  seeds.erase(std::unique(seeds.begin(), seeds.end()), seeds.end());
  std::vector<std::string> parts;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (j - i >= 2) {
      parts.push_back(absl::StrCat(seeds[i], "–", seeds[j]));
    } else {
      for (size_t k = i; k <= j; ++k) parts.push_back(absl::StrCat(seeds[k]));
    }
    i = j + 1;
  }
  return absl::StrJoin(parts, ", ");
}

std::string RunsText(const std::vector<const RunSetup*>& runs) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> groups;
  for (const RunSetup* run : runs) {
    const std::string name = absl::StrCat(run->env, " / ", run->method);
    if (groups.empty() || groups.back().first != name) groups.push_back({name, {}});
    groups.back().second.push_back(run->seed);
  }
  std::vector<std::string> parts;
  for (const auto& [name, seeds] : groups) {
    parts.push_back(absl::StrCat(name, seeds.size() == 1 ? " seed " : " seeds ", SeedsText(seeds)));
  }
  return absl::StrJoin(parts, "; ");
}

std::string SetupLine(const ReportSetup& setup,
                      const std::function<bool(const RunSetup&)>& included) {
  std::set<RunBudget> budgets;
  std::map<std::string, std::set<RunBudget>> env_budgets;
  std::map<std::pair<std::string, std::string>, std::vector<int64_t>> cells;
  size_t unparsed = 0;
  for (const RunSetup& run : setup.runs) {
    if (!included(run)) continue;
    cells[{run.env, run.method}].push_back(run.seed);
    if (run.parsed_as.empty()) {
      ++unparsed;
      continue;
    }
    budgets.insert(run.budget);
    env_budgets[run.env].insert(run.budget);
  }
  std::vector<std::string> parts;
  if (budgets.size() == 1) {
    parts.push_back(BudgetText(*budgets.begin()));
  } else if (budgets.size() > 1) {
    const bool per_env = std::all_of(env_budgets.begin(), env_budgets.end(),
                                     [](const auto& entry) { return entry.second.size() == 1; });
    parts.push_back(per_env ? "budgets differ between envs (index.md, Budget)"
                            : "budgets differ within an env (index.md, Warnings)");
  }
  if (unparsed > 0) {
    parts.push_back(absl::StrCat("the configs of ", Plural(unparsed, "run", "runs"),
                                 " do not parse (index.md, Warnings)"));
  }
  if (budgets.empty()) {
    // no config parsed: nothing is known of the settings either
  } else if (setup.settings.empty()) {
    parts.push_back("SAC at its defaults, each method its own part");
  } else {
    std::vector<std::string> shared, differing;
    for (const SettingRow& row : setup.settings) {
      std::set<std::string> values;
      for (const std::string& value : row.values) {
        if (value != "–") values.insert(value);
      }
      if (values.size() == 1 && values.begin()->find(" / ") == std::string::npos) {
        shared.push_back(absl::StrCat(row.field, " ", *values.begin()));
      } else {
        differing.push_back(row.field);
      }
    }
    std::string text = "SAC beyond its defaults: ";
    if (!shared.empty()) absl::StrAppend(&text, absl::StrJoin(shared, ", "));
    if (!differing.empty()) {
      absl::StrAppend(&text, shared.empty() ? "" : "; ", absl::StrJoin(differing, ", "),
                      differing.size() == 1 ? " differs" : " differ",
                      " between methods (index.md, Configuration)");
    }
    parts.push_back(text);
  }
  std::set<std::vector<int64_t>> seed_sets;
  size_t fewest = SIZE_MAX, most = 0;
  for (auto& [cell, seeds] : cells) {
    std::sort(seeds.begin(), seeds.end());
    seed_sets.insert(seeds);
    fewest = std::min(fewest, seeds.size());
    most = std::max(most, seeds.size());
  }
  if (seed_sets.size() == 1) {
    const std::vector<int64_t>& seeds = *seed_sets.begin();
    parts.push_back(absl::StrCat(Plural(seeds.size(), "seed", "seeds"), " (", SeedsText(seeds),
                                 ") per env × method"));
  } else if (!seed_sets.empty()) {
    parts.push_back(
        absl::StrCat(fewest == most ? absl::StrCat(fewest) : absl::StrCat(fewest, "–", most),
                     " seeds per env × method, not the same ones (index.md, Seeds)"));
  }
  parts.push_back("details in [index.md](index.md)");
  return absl::StrCat("*Runs:* ", absl::StrJoin(parts, " · "), ".");
}

std::string SetupMarkdown(const ReportSetup& setup) {
  std::string md = "## Budget\n\n";
  std::set<RunBudget> budgets;
  for (const RunSetup& run : setup.runs) {
    if (!run.parsed_as.empty()) budgets.insert(run.budget);
  }
  if (budgets.size() == 1) {
    absl::StrAppend(&md, "Every run whose config parsed: ", BudgetText(*budgets.begin()),
                    " (vector steps: random-action steps, then training steps with one update "
                    "each; evaluated every eval_every steps on eval_episodes episodes per "
                    "context).\n");
  } else if (budgets.size() > 1) {
    ReportTable table({"Env", "Method", "Budget", "Seeds"});
    std::map<std::tuple<std::string, std::string, RunBudget>, std::vector<int64_t>> seeds;
    std::vector<std::tuple<std::string, std::string, RunBudget>> order;
    for (const RunSetup& run : setup.runs) {
      if (run.parsed_as.empty()) continue;
      auto key = std::make_tuple(run.env, run.method, run.budget);
      if (seeds.count(key) == 0) order.push_back(key);
      seeds[key].push_back(run.seed);
    }
    for (const auto& key : order) {
      table.AddRow({std::get<0>(key), std::get<1>(key), BudgetText(std::get<2>(key)),
                    SeedsText(seeds[key])});
    }
    md += table.Markdown();
  }
  std::vector<const RunSetup*> unparsed;
  for (const RunSetup& run : setup.runs) {
    if (run.parsed_as.empty()) unparsed.push_back(&run);
  }
  if (!unparsed.empty()) {
    absl::StrAppend(&md, budgets.empty() ? "" : "\n", "The configs of ",
                    Plural(unparsed.size(), "run do", "runs do"),
                    " not parse as a contextual.RunConfig (", unparsed.front()->parse_error,
                    "): their budget is unknown: ", RunsText(unparsed), ".\n");
  }

  md += "\n## Configuration\n\n";
  if (budgets.empty()) {
    md += "Unknown: no run's config parsed.\n";
  } else {
    if (setup.settings.empty()) {
      md += "SAC (rl/sac_config.proto) runs at its defaults in every method, the budget aside.\n";
    } else {
      md +=
          "SAC settings (rl/sac_config.proto) that a method runs away from the default, or "
          "that differ between methods (the budget aside; the execution fields, such as "
          "gemm_threads, never change the numbers and are left out):\n\n";
      std::vector<std::string> header = {"Setting", "Default"};
      header.insert(header.end(), setup.methods.begin(), setup.methods.end());
      ReportTable table(header);
      for (const SettingRow& setting : setup.settings) {
        std::vector<std::string> line = {setting.field, setting.default_value};
        line.insert(line.end(), setting.values.begin(), setting.values.end());
        table.AddRow(line);
      }
      md += table.Markdown();
    }
    md +=
        "\nEach method's part (contextual/run_config.proto: its name, then the fields set to "
        "other than the proto's default; a list is shown whenever it is set, though an empty "
        "one may mean the same):\n\n";
    for (size_t m = 0; m < setup.methods.size(); ++m) {
      // an escaped '*' (DMA*) cannot close the bold early
      absl::StrAppend(&md, "- **", absl::StrReplaceAll(setup.methods[m], {{"*", "\\*"}}),
                      "**: ", setup.method_settings[m], "\n");
    }
  }

  md += "\n## Seeds\n\nSeeds of the complete runs of each env × method.\n\n";
  std::vector<std::string> header = {"Env"};
  header.insert(header.end(), setup.methods.begin(), setup.methods.end());
  ReportTable table(header);
  for (const std::string& env : setup.envs) {
    std::vector<std::string> line = {env};
    for (const std::string& method : setup.methods) {
      std::vector<int64_t> seeds;
      for (const RunSetup& run : setup.runs) {
        if (run.env == env && run.method == method) seeds.push_back(run.seed);
      }
      line.push_back(seeds.empty() ? "–" : absl::StrCat(seeds.size(), " (", SeedsText(seeds), ")"));
    }
    table.AddRow(line);
  }
  return md + table.Markdown();
}

}  // namespace ctxrl::eval
