#include "eval/reproduction/reproduction_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "contextual/run_config.h"
#include "contextual/run_config.pb.h"
#include "eval/report.h"
#include "eval/reproduction/ledger.h"
#include "results/scoring.h"
#include "rl/sac_config.h"

namespace ctxrl::eval::reproduction {
namespace {

using results::ContextSetName;
using results::RunResult;

constexpr char kHeadlineMethod[] = "DMA*-SH";
constexpr int kNumSets = 3;  // train, eval_in, eval_out

// One run, scored per set by the max-of-last-two rule and by its final evaluation alone.
struct ScoredRun {
  const RunResult* run = nullptr;
  double score[kNumSets] = {};
  double final_aer[kNumSets] = {};
  // the mean over the three sets at each evaluation step
  std::vector<std::pair<int64_t, double>> all_curve;
  double Score() const { return (score[0] + score[1] + score[2]) / kNumSets; }
  double Final() const { return (final_aer[0] + final_aer[1] + final_aer[2]) / kNumSets; }
};

// The runs of one (env, method label), by seed.
struct Cell {
  std::string env, label;
  CellMethod method;
  std::vector<ScoredRun> runs;
  std::string config;  // contextual::RunConfigKey(config_text) of its first run
};

absl::StatusOr<ScoredRun> Score(const RunResult& run) {
  ScoredRun scored;
  scored.run = &run;
  std::map<int64_t, double> sum_by_step;
  std::map<int64_t, int> sets_by_step;
  const std::vector<results::ContextSet> sets = results::PaperContextSets();
  for (int s = 0; s < kNumSets; ++s) {
    std::vector<double> aer;
    for (const results::Evaluation& evaluation : run.evaluations()) {
      for (const results::SetEvaluation& set : evaluation.sets()) {
        if (set.set() != sets[s]) continue;
        for (const results::ContextReturns& context : set.contexts()) {
          if (context.episode_returns().empty() && context.num_episodes() <= 0) {
            return absl::InvalidArgumentError(absl::StrCat(
                "run ", run.env(), " / ", run.method(), " / seed ", run.seed(), ": set ",
                ContextSetName(sets[s]), " at step ", evaluation.step(), ", context ",
                context.context_index(), " has no returns"));
          }
        }
        if (set.contexts().empty()) continue;
        aer.push_back(results::SetAverageReturn(set));
        sum_by_step[evaluation.step()] += aer.back();
        ++sets_by_step[evaluation.step()];
      }
    }
    if (aer.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("run ", run.env(), " / ", run.method(),
                                                     " / seed ", run.seed(),
                                                     " has no evaluation of set ",
                                                     ContextSetName(sets[s])));
    }
    scored.score[s] = results::RunScore(aer);
    scored.final_aer[s] = aer.back();
  }
  for (const auto& [step, sum] : sum_by_step) {
    if (sets_by_step[step] == kNumSets) scored.all_curve.emplace_back(step, sum / kNumSets);
  }
  return scored;
}

// The first line where two config texts differ, for the mixed-config message.
std::string FirstDifference(const std::string& a, const std::string& b) {
  std::vector<std::string> la = absl::StrSplit(a, '\n'), lb = absl::StrSplit(b, '\n');
  for (size_t i = 0; i < std::max(la.size(), lb.size()); ++i) {
    const std::string x = i < la.size() ? la[i] : "(end)";
    const std::string y = i < lb.size() ? lb[i] : "(end)";
    if (x != y) return absl::StrCat("'", x, "' against '", y, "'");
  }
  return "(none)";
}

// The paper's column a method is compared with: its own, but the Amago agent reduced to fit a
// 2-core machine (docs/methods.md) stands in the paper's Amago column, labelled as reduced.
std::string PaperColumn(const std::string& method) {
  return method == "Amago (reduced)" ? "Amago" : method;
}

// ---- small statistics ----

struct MeanCi {
  double mean = 0.0, lower = 0.0, upper = 0.0;
  int n = 0;
};

MeanCi MeanWithCi(const std::vector<double>& values, const BootstrapOptions& options) {
  MeanCi out;
  out.n = static_cast<int>(values.size());
  ScoreMatrix m(static_cast<Eigen::Index>(values.size()), 1);
  for (size_t i = 0; i < values.size(); ++i) m(static_cast<Eigen::Index>(i), 0) = values[i];
  const IntervalEstimate ci = StratifiedBootstrapCi(m, Mean, options);
  out.mean = ci.point;
  out.lower = ci.lower;
  out.upper = ci.upper;
  return out;
}

double StdDev(const std::vector<double>& values) {  // population (ddof = 0), as Table 2's
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  return std::sqrt(ss / static_cast<double>(values.size()));
}

// ---- formatting ----

std::string Row(const std::vector<std::string>& cells) {
  return absl::StrCat("| ", absl::StrJoin(cells, " | "), " |\n");
}

std::string Header(const std::vector<std::string>& cells) {
  return Row(cells) + Row(std::vector<std::string>(cells.size(), "---"));
}

std::string F1(double v) { return absl::StrFormat("%.1f", v); }
std::string F2(double v) { return absl::StrFormat("%.2f", v); }
std::string Signed1(double v) { return absl::StrFormat("%+.1f", v); }

std::string CiText(const MeanCi& ci) {
  if (ci.n < 2) return absl::StrCat(F1(ci.mean), " (one seed)");
  return absl::StrCat(F1(ci.mean), " [", F1(ci.lower), ", ", F1(ci.upper), "]");
}

std::string Csv(double v) { return absl::StrFormat("%.10g", v); }

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (char c : s) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

// The paper prints whole numbers: its value counts as inside our CI when it lies within the
// CI widened by half a unit on each side.
constexpr double kPaperRounding = 0.5;

std::string InCi(const MeanCi& ci, double paper) {
  if (ci.n < 2) return "–";
  return paper >= ci.lower - kPaperRounding && paper <= ci.upper + kPaperRounding ? "yes" : "no";
}

std::string SeedList(const Cell& cell) {
  std::vector<std::string> seeds;
  for (const ScoredRun& run : cell.runs) seeds.push_back(absl::StrCat(run.run->seed()));
  return absl::StrJoin(seeds, ", ");
}

std::string Budget(const RunResult& run) {
  const absl::StatusOr<contextual::RunConfig> config =
      contextual::ReadRunConfig(run.config_text());
  if (!config.ok()) return "(config unreadable)";
  return absl::StrCat(config->schedule().learning_starts(), " random + ",
                      config->schedule().total_steps(), " training vector steps, evaluated every ",
                      config->evaluation().every(), " with ", config->evaluation().episodes(),
                      " episodes per context");
}

}  // namespace

absl::StatusOr<ReproductionFiles> BuildReproductionReport(const ReproductionInputs& inputs,
                                                          const ReproductionOptions& options) {
  const BootstrapOptions& bootstrap = options.bootstrap;
  // ---- cells: runs with provenance, grouped by (env, method label) ----
  std::vector<const RunResult*> without_provenance;
  std::map<std::pair<std::string, std::string>, Cell> cells;
  std::vector<std::string> warnings = inputs.skipped;
  for (const RunResult& run : inputs.runs) {
    if (!run.has_provenance()) {
      without_provenance.push_back(&run);
      continue;
    }
    CTXRL_ASSIGN_OR_RETURN(ScoredRun scored, Score(run));
    Cell& cell = cells[{run.env(), run.method()}];
    const std::string config = contextual::RunConfigKey(run.config_text());
    if (cell.runs.empty()) {
      cell.env = run.env();
      cell.label = run.method();
      cell.method = SplitMethodLabel(run.method());
      cell.config = config;
    } else if (config != cell.config) {
      const std::string message = absl::StrCat(
          "cell ", run.env(), " / ", run.method(), ": seed ", run.seed(),
          " ran another configuration than seed ", cell.runs.front().run->seed(), " (",
          FirstDifference(config, cell.config), ")");
      if (!options.allow_mixed_configs) {
        return absl::InvalidArgumentError(
            absl::StrCat(message, "; give each configuration a variant of its own, or pass "
                                  "--allow_mixed_configs to report them as one cell"));
      }
      warnings.push_back(message);
    }
    cell.runs.push_back(scored);
  }
  for (auto& [key, cell] : cells) {
    std::sort(cell.runs.begin(), cell.runs.end(), [](const ScoredRun& a, const ScoredRun& b) {
      return a.run->seed() < b.run->seed();
    });
  }

  // the paper's cells and the known envs and methods, in the paper's order
  std::map<std::pair<std::string, std::string>, double> paper;
  for (const PaperCell& cell : inputs.paper.cells()) paper[{cell.env(), cell.method()}] = cell.aer();
  // every env with a cell; of them, those the paper's Table 2 has (Table 2, Norm. Mean, the
  // headline and Figure 2 are about these) and the later release's, which it does not
  std::set<std::string> in_table2;
  for (const PaperCell& cell : inputs.paper.cells()) in_table2.insert(cell.env());
  std::vector<std::string> envs, paper_envs, later_envs;
  for (const std::string& env : KnownEnvs()) {
    for (const auto& [key, cell] : cells) {
      if (key.first == env) {
        envs.push_back(env);
        (in_table2.count(env) > 0 ? paper_envs : later_envs).push_back(env);
        break;
      }
    }
  }
  std::vector<std::string> labels;
  for (const auto& [key, cell] : cells) labels.push_back(key.second);
  labels = OrderMethods(labels);
  auto find_cell = [&](const std::string& env, const std::string& label) -> const Cell* {
    auto it = cells.find({env, label});
    return it == cells.end() ? nullptr : &it->second;
  };
  auto all_scores = [](const Cell& cell) {
    std::vector<double> v;
    for (const ScoredRun& run : cell.runs) v.push_back(run.Score());
    return v;
  };
  int num_runs = 0;
  double cpu_seconds = 0.0;
  for (const auto& [key, cell] : cells) {
    num_runs += static_cast<int>(cell.runs.size());
    for (const ScoredRun& run : cell.runs) cpu_seconds += run.run->provenance().cpu_seconds();
  }

  ReproductionFiles files;
  std::string& md = files.markdown;
  md = absl::StrCat(
      "# Results: the paper's Table 2 from this build\n\n",
      "Written by `", inputs.command, "` from the ledger `", inputs.ledger_path, "` (", num_runs,
      " runs in ", cells.size(),
      " cells); do not edit it by hand. What the ledger is and how its runs are made: "
      "`eval/reproduction/README.md`.\n\n"
      "A cell is one env and method (a deviation from the defaults is named in brackets, "
      "e.g. `DMA*-SH [mask0.4]`). A run's score on a context set is the maximum of its AER "
      "over the last two evaluations; its cell value is the mean of its three sets' scores, "
      "as in the paper's Table 2. *Ours* is the mean over seeds with a 95 % percentile "
      "bootstrap CI over seeds (",
      bootstrap.reps,
      " resamples); *in CI* asks whether the paper's printed value lies in that CI widened by "
      "the half unit the paper rounds to. With one seed there is no CI.\n");

  // ---- the grid's progress ----
  md += "\n## The grid's progress\n\n";
  md += Header({"stage", "what", "cells finished", "runs finished"});
  for (const GridStage& stage : inputs.grid.stage()) {
    std::vector<std::string> variants(stage.variants().begin(), stage.variants().end());
    if (variants.empty()) variants.push_back("default");
    int cells_total = 0, cells_done = 0, runs_total = 0, runs_done = 0;
    for (const std::string& env : stage.envs()) {
      for (const std::string& method : stage.methods()) {
        for (const std::string& variant : variants) {
          const std::string label =
              variant == "default" ? method : absl::StrCat(method, " [", variant, "]");
          const Cell* cell = find_cell(env, label);
          int done = 0;
          for (int64_t seed : stage.seeds()) {
            if (cell == nullptr) continue;
            for (const ScoredRun& run : cell->runs) done += run.run->seed() == seed ? 1 : 0;
          }
          ++cells_total;
          runs_total += stage.seeds_size();
          runs_done += done;
          cells_done += done == stage.seeds_size() ? 1 : 0;
        }
      }
    }
    md += Row({stage.name(), stage.description(), absl::StrCat(cells_done, " / ", cells_total),
               absl::StrCat(runs_done, " / ", runs_total)});
  }

  // ---- Table 2 ----
  md += "\n## Table 2 beside the paper\n\n";
  md += Header({"env", "method", "seeds", "ours [95 % CI]", "paper", "Δ", "paper in CI"});
  std::map<std::string, std::map<std::string, double>> oracle_by_env;  // env -> set -> AER
  for (const OracleAer& row : inputs.oracle) oracle_by_env[row.env][row.set] = row.aer;
  int inside = 0, outside = 0;
  std::vector<std::string> outside_cells;
  for (const std::string& env : paper_envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr || cell->method.variant != "default") continue;
      const MeanCi ci = MeanWithCi(all_scores(*cell), bootstrap);
      auto p = paper.find({env, PaperColumn(cell->method.method)});
      std::string paper_text = "–", delta = "–", in_ci = "–";
      if (p != paper.end()) {
        paper_text = absl::StrFormat("%.0f", p->second);
        delta = Signed1(ci.mean - p->second);
        in_ci = InCi(ci, p->second);
        if (in_ci == "yes") ++inside;
        if (in_ci == "no") {
          ++outside;
          outside_cells.push_back(absl::StrCat(env, " / ", label));
        }
      }
      md += Row({env, label, SeedList(*cell), CiText(ci), paper_text, delta, in_ci});
    }
    auto oracle = oracle_by_env.find(env);
    if (oracle != oracle_by_env.end() && oracle->second.size() == kNumSets) {
      double sum = 0.0;
      for (const auto& [set, aer] : oracle->second) sum += aer;
      md += Row({env, "*oracle (told the context)*", "–", F1(sum / kNumSets), "–", "–", "–"});
    }
  }
  md += absl::StrCat("\nOf the cells with two seeds or more, ", inside,
                     " hold the paper's value inside our CI and ", outside, " do not",
                     outside_cells.empty() ? "" : absl::StrCat(" (", absl::StrJoin(outside_cells, "; "), ")"),
                     ".\n");

  // ---- the later release's envs ----
  if (!later_envs.empty()) {
    md += "\n## The later release's environments\n\n"
          "Envs of the authors' later release that Table 2 does not have (docs/environments.md), "
          "so no paper value stands beside them and they enter neither Norm. Mean, the headline "
          "nor Figure 2. *Normalised* divides the cell by the env's upper bound "
          "(eval/statistics.h).\n\n";
    md += Header({"env", "method", "seeds", "ours [95 % CI]", "normalised", "bound"});
    for (const std::string& env : later_envs) {
      CTXRL_ASSIGN_OR_RETURN(NormalizationBounds bounds, BoundsForEnv(env));
      for (const std::string& label : labels) {
        const Cell* cell = find_cell(env, label);
        if (cell == nullptr || cell->method.variant != "default") continue;
        const MeanCi ci = MeanWithCi(all_scores(*cell), bootstrap);
        md += Row({env, label, SeedList(*cell), CiText(ci), F2(Normalize(ci.mean, bounds)),
                   F1(bounds.upper)});
      }
    }
  }

  // ---- Norm. Mean ----
  md += "\n## Norm. Mean\n\n"
        "Each method's mean over the envs it has cells on of its min-max normalised cell "
        "values, beside the paper's cells on the same envs normalised alike, and the paper's "
        "printed row (all six envs).\n\n";
  md += Header({"method", "envs", "ours", "paper, same envs", "paper, printed"});
  std::map<std::string, double> printed;
  for (const PaperNormMean& row : inputs.paper.norm_mean()) printed[row.method()] = row.value();
  for (const std::string& label : labels) {
    if (SplitMethodLabel(label).variant != "default") continue;
    std::vector<std::string> used;
    double ours = 0.0, theirs = 0.0;
    int theirs_n = 0;
    for (const std::string& env : paper_envs) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr) continue;
      CTXRL_ASSIGN_OR_RETURN(NormalizationBounds bounds, BoundsForEnv(env));
      std::vector<double> scores = all_scores(*cell);
      double mean = 0.0;
      for (double s : scores) mean += s;
      ours += Normalize(mean / static_cast<double>(scores.size()), bounds);
      auto p = paper.find({env, PaperColumn(label)});
      if (p != paper.end()) {
        theirs += Normalize(p->second, bounds);
        ++theirs_n;
      }
      used.push_back(env);
    }
    if (used.empty()) continue;  // cells on the later envs alone
    const double n = static_cast<double>(used.size());
    auto pr = printed.find(PaperColumn(label));
    md += Row({label, absl::StrJoin(used, ", "), F2(ours / n),
               theirs_n == static_cast<int>(used.size()) ? F2(theirs / n) : "–",
               pr == printed.end() ? "–" : F2(pr->second)});
  }

  // ---- the headline: DMA*-SH against every other method ----
  md += absl::StrCat("\n## ", kHeadlineMethod,
                     " against every other method\n\n"
                     "On the envs both have cells on: the normalised mean of each (as Norm. "
                     "Mean), and the probability that a run of ",
                     kHeadlineMethod,
                     " scores higher than one of the other (POI, per set, over the normalised "
                     "run scores of the envs both have, with the lowest seeds so that each env "
                     "counts as many; 95 % bootstrap CI).\n\n");
  md += Header({"other", "envs", absl::StrCat(kHeadlineMethod, " norm. mean"), "other's",
                "POI train", "POI eval_in", "POI eval_out"});
  for (const std::string& other : labels) {
    if (other == kHeadlineMethod || SplitMethodLabel(other).variant != "default") continue;
    std::vector<std::string> common;
    for (const std::string& env : paper_envs) {
      if (find_cell(env, kHeadlineMethod) != nullptr && find_cell(env, other) != nullptr) {
        common.push_back(env);
      }
    }
    if (common.empty()) continue;
    double ours = 0.0, theirs = 0.0;
    size_t rows_x = SIZE_MAX, rows_y = SIZE_MAX;
    for (const std::string& env : common) {
      CTXRL_ASSIGN_OR_RETURN(NormalizationBounds bounds, BoundsForEnv(env));
      auto mean_of = [&](const Cell& cell) {
        double m = 0.0;
        for (const ScoredRun& run : cell.runs) m += run.Score();
        return Normalize(m / static_cast<double>(cell.runs.size()), bounds);
      };
      ours += mean_of(*find_cell(env, kHeadlineMethod));
      theirs += mean_of(*find_cell(env, other));
      rows_x = std::min(rows_x, find_cell(env, kHeadlineMethod)->runs.size());
      rows_y = std::min(rows_y, find_cell(env, other)->runs.size());
    }
    std::vector<std::string> row = {other, absl::StrJoin(common, ", "),
                                    F2(ours / static_cast<double>(common.size())),
                                    F2(theirs / static_cast<double>(common.size()))};
    for (int s = 0; s < kNumSets; ++s) {
      ScoreMatrix x(static_cast<Eigen::Index>(rows_x), static_cast<Eigen::Index>(common.size()));
      ScoreMatrix y(static_cast<Eigen::Index>(rows_y), static_cast<Eigen::Index>(common.size()));
      for (size_t e = 0; e < common.size(); ++e) {
        CTXRL_ASSIGN_OR_RETURN(NormalizationBounds bounds, BoundsForEnv(common[e]));
        const Cell& cx = *find_cell(common[e], kHeadlineMethod);
        const Cell& cy = *find_cell(common[e], other);
        for (size_t r = 0; r < rows_x; ++r) {
          x(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
              Normalize(cx.runs[r].score[s], bounds);
        }
        for (size_t r = 0; r < rows_y; ++r) {
          y(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(e)) =
              Normalize(cy.runs[r].score[s], bounds);
        }
      }
      const IntervalEstimate poi = ProbabilityOfImprovementCi(x, y, bootstrap);
      row.push_back(absl::StrFormat("%.2f [%.2f, %.2f]", poi.point, poi.lower, poi.upper));
    }
    md += Row(row);
  }

  // ---- per-set AER ----
  md += "\n## AER per context set\n\nMean ± standard deviation over seeds (ddof = 0) of the "
        "run scores.\n\n";
  md += Header({"env", "method", "seeds", "train", "eval_in", "eval_out"});
  for (const std::string& env : envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr) continue;
      std::vector<std::string> row = {env, label, absl::StrCat(cell->runs.size())};
      for (int s = 0; s < kNumSets; ++s) {
        std::vector<double> v;
        for (const ScoredRun& run : cell->runs) v.push_back(run.score[s]);
        double mean = 0.0;
        for (double x : v) mean += x;
        mean /= static_cast<double>(v.size());
        row.push_back(absl::StrCat(F1(mean), " ± ", F1(StdDev(v))));
      }
      md += Row(row);
    }
    auto oracle = oracle_by_env.find(env);
    if (oracle != oracle_by_env.end()) {
      std::vector<std::string> row = {env, "*oracle*", "–"};
      for (results::ContextSet set : results::PaperContextSets()) {
        auto it = oracle->second.find(ContextSetName(set));
        row.push_back(it == oracle->second.end() ? "–" : F1(it->second));
      }
      md += Row(row);
    }
  }

  // ---- Figure 2: IQM per set, from eval/report.h over the default cells ----
  std::vector<RunResult> default_runs;
  for (const auto& [key, cell] : cells) {
    if (cell.method.variant != "default" || in_table2.count(key.first) == 0) continue;
    for (const ScoredRun& run : cell.runs) default_runs.push_back(*run.run);
  }
  std::vector<std::string> report_warnings;
  if (!default_runs.empty()) {
    ReportOptions report_options;
    report_options.bootstrap = bootstrap;
    report_options.tsne_max_points = 0;
    CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(default_runs, report_options));
    md += "\n## IQM per context set (Figure 2)\n\n"
          "Interquartile mean of the normalised run scores over seeds × envs, with 95 % "
          "stratified-bootstrap CIs (eval/report.h): over the envs every method has runs on, "
          "and as many seeds per env as the method with the fewest.\n\n";
    md += Header({"set", "method", "IQM [95 % CI]", "envs", "seeds"});
    for (const IqmRow& row : report.iqm) {
      md += Row({row.set, row.method,
                 absl::StrFormat("%.3f [%.3f, %.3f]", row.iqm.point, row.iqm.lower,
                                 row.iqm.upper),
                 absl::StrCat(row.num_envs), absl::StrCat(row.num_runs)});
    }
    report_warnings = report.warnings;
    files.curves_csv = "env,method,set,step,mean,std,seeds\n";
    for (const CurveRow& row : report.curves) {
      absl::StrAppend(&files.curves_csv, row.env, ",", CsvField(row.method), ",", row.set, ",",
                      row.step, ",", Csv(row.mean), ",", Csv(row.std), ",", row.num_seeds,
                      "\n");
    }
  }

  // ---- Figure 8: learning curves, at quarters of the budget ----
  md += "\n## Learning curves (Figure 8)\n\n"
        "The mean over seeds of the three sets' mean AER at each quarter of the run; every "
        "evaluation of every set is in `eval/reproduction/tables/learning_curves.csv`.\n\n";
  md += Header({"env", "method", "0", "¼", "½", "¾", "end"});
  for (const std::string& env : envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr) continue;
      std::vector<std::string> row = {env, label};
      const auto& curve = cell->runs.front().all_curve;
      for (int q = 0; q <= 4; ++q) {
        const size_t index = (curve.size() - 1) * static_cast<size_t>(q) / 4;
        const int64_t step = curve[index].first;
        double sum = 0.0;
        int n = 0;
        for (const ScoredRun& run : cell->runs) {
          for (const auto& [s, v] : run.all_curve) {
            if (s == step) {
              sum += v;
              ++n;
            }
          }
        }
        row.push_back(n == 0 ? "–" : absl::StrCat(F1(sum / n), " <sub>", step, "</sub>"));
      }
      md += Row(row);
    }
  }

  // ---- deviations beside the defaults ----
  md += "\n## Deviations beside the defaults\n\n"
        "Each deviation's cell (eval/reproduction/README.md names what it changes) against the "
        "default cell of the same env and method.\n\n";
  md += Header({"env", "method", "variant", "seeds", "ours [95 % CI]", "default", "Δ vs default",
                "paper"});
  for (const std::string& env : envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr || cell->method.variant == "default") continue;
      const MeanCi ci = MeanWithCi(all_scores(*cell), bootstrap);
      const Cell* base = find_cell(env, cell->method.method);
      std::string base_text = "–", delta = "–";
      if (base != nullptr) {
        const MeanCi b = MeanWithCi(all_scores(*base), bootstrap);
        base_text = CiText(b);
        delta = Signed1(ci.mean - b.mean);
      }
      auto p = paper.find({env, PaperColumn(cell->method.method)});
      md += Row({env, cell->method.method, cell->method.variant, SeedList(*cell), CiText(ci),
                 base_text, delta, p == paper.end() ? "–" : absl::StrFormat("%.0f", p->second)});
    }
  }

  // ---- the run-score rule ----
  md += "\n## The run-score rule against the final evaluation\n\n"
        "The mean over seeds of the three sets' scores by the rule the tables use (the "
        "maximum of the last two evaluations, per set) and by the final evaluation alone.\n\n";
  md += Header({"env", "method", "seeds", "max of last two", "final alone", "Δ"});
  for (const std::string& env : envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr) continue;
      double rule = 0.0, last = 0.0;
      for (const ScoredRun& run : cell->runs) {
        rule += run.Score();
        last += run.Final();
      }
      const double n = static_cast<double>(cell->runs.size());
      md += Row({env, label, absl::StrCat(cell->runs.size()), F1(rule / n), F1(last / n),
                 Signed1((rule - last) / n)});
    }
  }

  // ---- the oracle ----
  if (!inputs.oracle.empty()) {
    md += "\n## The oracle's ceiling\n\n"
          "A controller that is told the context, on the same context sets and evaluation "
          "episodes (docs/oracle.md): the best AER a learner can reach on each set.\n\n";
    md += Header({"env", "set", "AER", "controller"});
    for (const OracleAer& row : inputs.oracle) {
      md += Row({row.env, row.set, F1(row.aer), row.controller});
    }
  }

  // ---- cost, budgets, commits, CPUs ----
  md += absl::StrFormat(
      "\n## What the grid cost\n\nCPU time (user + system) of each run, from its provenance; "
      "%d runs, %.1f core-hours in all.\n\n",
      num_runs, cpu_seconds / 3600.0);
  md += Header({"env", "method", "runs", "core-minutes per run", "wall minutes per run",
                "budget"});
  std::map<std::string, int> commits, cpus;
  for (const std::string& env : envs) {
    for (const std::string& label : labels) {
      const Cell* cell = find_cell(env, label);
      if (cell == nullptr) continue;
      double cpu = 0.0, wall = 0.0;
      for (const ScoredRun& run : cell->runs) {
        cpu += run.run->provenance().cpu_seconds();
        wall += run.run->provenance().wall_seconds();
        const results::Provenance& provenance = run.run->provenance();
        ++commits[absl::StrCat("`", provenance.commit(), "`", provenance.dirty() ? " (dirty)" : "")];
        ++cpus[provenance.cpu()];
      }
      const double n = static_cast<double>(cell->runs.size());
      md += Row({env, label, absl::StrCat(cell->runs.size()), F1(cpu / n / 60.0),
                 F1(wall / n / 60.0), Budget(*cell->runs.front().run)});
    }
  }
  md += "\n## Commits and CPUs\n\n";
  md += Header({"commit", "runs"});
  for (const auto& [commit, n] : commits) md += Row({commit, absl::StrCat(n)});
  md += "\n";
  md += Header({"CPU", "runs"});
  for (const auto& [cpu, n] : cpus) md += Row({cpu, absl::StrCat(n)});

  // ---- what the reader should know ----
  md += "\n## Warnings\n\n";
  std::vector<std::string> all_warnings = warnings;
  for (const RunResult* run : without_provenance) {
    all_warnings.push_back(absl::StrCat("run ", run->env(), " / ", run->method(), " / seed ",
                                        run->seed(),
                                        " has no provenance and is not counted in any table"));
  }
  for (const auto& [key, cell] : cells) {
    if (cell.runs.size() < 3) {
      all_warnings.push_back(absl::StrCat("cell ", cell.env, " / ", cell.label, " rests on ",
                                          cell.runs.size(), cell.runs.size() == 1 ? " seed" : " seeds"));
    }
  }
  all_warnings.insert(all_warnings.end(), report_warnings.begin(), report_warnings.end());
  if (all_warnings.empty()) md += "None.\n";
  for (const std::string& w : all_warnings) absl::StrAppend(&md, "- ", w, "\n");

  // ---- CSV files ----
  files.table2_csv = "env,method,variant,seeds,mean,ci_lower,ci_upper,paper\n";
  files.runs_csv =
      "env,method,seed,score_train,score_eval_in,score_eval_out,score,final,cpu_seconds,"
      "wall_seconds,commit,cpu\n";
  for (const auto& [key, cell] : cells) {
    const MeanCi ci = MeanWithCi(all_scores(cell), bootstrap);
    auto p = paper.find({cell.env, PaperColumn(cell.method.method)});
    absl::StrAppend(&files.table2_csv, cell.env, ",", CsvField(cell.method.method), ",",
                    CsvField(cell.method.variant), ",", cell.runs.size(), ",", Csv(ci.mean), ",",
                    Csv(ci.lower), ",", Csv(ci.upper), ",",
                    p == paper.end() ? "" : Csv(p->second), "\n");
    for (const ScoredRun& run : cell.runs) {
      const results::Provenance& provenance = run.run->provenance();
      absl::StrAppend(&files.runs_csv, cell.env, ",", CsvField(cell.label), ",",
                      run.run->seed(), ",", Csv(run.score[0]), ",", Csv(run.score[1]), ",",
                      Csv(run.score[2]), ",", Csv(run.Score()), ",", Csv(run.Final()), ",",
                      Csv(provenance.cpu_seconds()), ",", Csv(provenance.wall_seconds()), ",",
                      provenance.commit(), ",", CsvField(provenance.cpu()), "\n");
    }
  }
  return files;
}

}  // namespace ctxrl::eval::reproduction
