// File: eval/report_config.h
//
// What a report's runs were, read from each run's config_text (a contextual.RunConfig in text
// format, as //rl:train writes it; a bare rl.SacConfig, as the trainer writes without one, is
// read too): each run's budget and settings, the settings that set methods apart, the seeds of
// each env x method, and warnings when runs that a table sets side by side differ in budget or in
// configuration. The text helpers render these for the report's index.md and for the line under
// each table's title, so that a table read alone says what produced it.
//
//   ReportSetup setup = DescribeSetup(runs, report.envs, report.methods);
//   md += SetupLine(setup, [](const RunSetup&) { return true; });
#ifndef CTXRL_EVAL_REPORT_CONFIG_H_
#define CTXRL_EVAL_REPORT_CONFIG_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "absl/types/span.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

// The rl.SacConfig schedule fields that set a run's budget (vector steps; episodes per context).
struct RunBudget {
  int64_t learning_starts = 0;
  int64_t total_steps = 0;
  int64_t eval_every = 0;
  int64_t eval_episodes = 0;

  friend bool operator<(const RunBudget& a, const RunBudget& b) {
    return std::tie(a.learning_starts, a.total_steps, a.eval_every, a.eval_episodes) <
           std::tie(b.learning_starts, b.total_steps, b.eval_every, b.eval_episodes);
  }
  friend bool operator==(const RunBudget& a, const RunBudget& b) { return !(a < b) && !(b < a); }
};

// "learning_starts 5000, total_steps 100000, eval_every 5000, eval_episodes 10".
std::string BudgetText(const RunBudget& budget);

// One run's configuration.
struct RunSetup {
  std::string env, method;
  int64_t seed = 0;
  // What config_text parsed as: "contextual.RunConfig", "rl.SacConfig", or "" for neither, when
  // parse_error holds the RunConfig parser's message and nothing below but config_key is known.
  std::string parsed_as;
  std::string parse_error;
  RunBudget budget;
  // The method's registry name (RunConfig.name; "" for a text that names none).
  std::string method_name;
  // The effective value (its default when unset) of every field of the SAC learner (by field
  // name) and of the schedule and evaluation ("schedule.batch_per_context"), the budget's four
  // excepted, as text format prints it ("0.001", "true", "[256, 256]"). Execution fields never
  // change the numbers and are left out.
  std::map<std::string, std::string> sac;
  // The agent's other fields that differ from their defaults, by path ("encoder.mask_rate",
  // "amago.gru_layers").
  std::map<std::string, std::string> method_fields;
  // contextual::RunConfigKey(config_text): equal exactly for runs of one configuration.
  std::string config_key;
};

// A SacConfig field that some method runs away from its default, or on which methods differ.
struct SettingRow {
  std::string field;  // "critic_learning_rate"
  std::string default_value;
  // One per ReportSetup::methods entry: its runs' value, "a / b" when they differ, "–" when the
  // method has no run whose config parsed.
  std::vector<std::string> values;
};

struct ReportSetup {
  std::vector<std::string> envs, methods;  // as the report orders them
  std::vector<RunSetup> runs;              // in envs, methods, seed order
  std::vector<SettingRow> settings;        // in SacConfig field order
  // One per method (methods order): "dma_star_sh" and its fields away from the defaults,
  // "dma_star_sh: context_use CONTEXT_USE_SHARED_HYPERNETWORK, encoder.z_dim 16"; "–" for a
  // method without a parsed config; "a / b" parts where its runs differ.
  std::vector<std::string> method_settings;
  // What the reader must know, each naming the runs: runs of one env that differ in budget
  // (they share a row of Table 2 and a column of the IQM); runs of one env x method that differ
  // in configuration beyond the budget (contextual::RunConfigKey unequal); configs that
  // parse as neither message.
  std::vector<std::string> warnings;
};

// Describes `runs`. REQUIRES: every run's env is in `envs` and its method in `methods`; no two
// runs share (env, method, seed).
ReportSetup DescribeSetup(absl::Span<const results::RunResult> runs,
                          const std::vector<std::string>& envs,
                          const std::vector<std::string>& methods);

// Seeds, sorted, contiguous ones as a range: "0–4", "0, 2, 5", "3".
std::string SeedsText(std::vector<int64_t> seeds);

// Runs grouped by env and method, in order: "di / DR seeds 0–1; ode / DMA seed 3".
std::string RunsText(const std::vector<const RunSetup*>& runs);

// The line under a table's title: budget, settings and seeds of the runs `included` selects,
// e.g. "*Runs:* learning_starts 1000, total_steps 20000, eval_every 5000, eval_episodes 2 ·
// each method's preset, SacConfig defaults otherwise · 2 seeds (0–1) per env × method · details
// in [index.md](index.md)." Mixed budgets or seeds say so and point to index.md.
std::string SetupLine(const ReportSetup& setup,
                      const std::function<bool(const RunSetup&)>& included);

// index.md's "Budget", "Configuration" and "Seeds" sections (Markdown, "## " headings).
std::string SetupMarkdown(const ReportSetup& setup);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_CONFIG_H_
