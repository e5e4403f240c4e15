#include "eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "eval/method_order.h"
#include "eval/report_csv.h"
#include "eval/report_index.h"
#include "eval/representation.h"
#include "eval/statistics.h"
#include "results/results.pb.h"
#include "results/results_io.h"
#include "results/scoring.h"

namespace ctxrl::eval {
namespace {

using results::AverageEpisodicReturn;
using results::ContextSetName;
using results::PaperContextSets;
using results::RunScore;

// The seed of one interval: a stable hash (FNV-1a) of what it is for, so an interval
// does not change when other methods are added to the results.
uint64_t IntervalSeed(uint64_t seed, std::initializer_list<absl::string_view> parts) {
  uint64_t h = 1469598103934665603ull ^ MixBits(seed);
  for (absl::string_view part : parts) {
    for (char c : part) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator
    h *= 1099511628211ull;
  }
  return h;
}

std::string RunName(const results::RunResult& run) {
  return absl::StrCat("(", run.env(), ", ", run.method(), ", seed ", run.seed(), ")");
}

// Per-set AER at every evaluation and the run score, for one run.
struct ScoredRun {
  int64_t seed = 0;
  std::map<results::ContextSet, std::vector<std::pair<int64_t, double>>> aer_by_step;
  std::map<results::ContextSet, double> score;
  const results::RunResult* run = nullptr;
};

absl::StatusOr<ScoredRun> ScoreRun(const results::RunResult& run) {
  ScoredRun scored;
  scored.seed = run.seed();
  scored.run = &run;
  for (const results::Evaluation& evaluation : run.evaluations()) {
    for (const results::SetEvaluation& set : evaluation.sets()) {
      if (set.contexts().empty()) {
        return absl::InvalidArgumentError(absl::StrCat("run ", RunName(run), ": set ",
                                                       ContextSetName(set.set()), " at step ",
                                                       evaluation.step(), " has no contexts"));
      }
      std::vector<double> context_means;
      for (const results::ContextReturns& context : set.contexts()) {
        if (context.episode_returns().empty() && context.num_episodes() <= 0) {
          return absl::InvalidArgumentError(absl::StrCat(
              "run ", RunName(run), ": set ", ContextSetName(set.set()), " at step ",
              evaluation.step(), ", context ", context.context_index(), " has no episode returns"));
        }
        context_means.push_back(results::ContextMeanReturn(context));
      }
      scored.aer_by_step[set.set()].emplace_back(evaluation.step(),
                                                 AverageEpisodicReturn(context_means));
    }
  }
  for (results::ContextSet set : PaperContextSets()) {
    auto it = scored.aer_by_step.find(set);
    if (it == scored.aer_by_step.end()) {
      return absl::InvalidArgumentError(
          absl::StrCat("run ", RunName(run), " has no evaluation of set ", ContextSetName(set)));
    }
    std::stable_sort(it->second.begin(), it->second.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<double> aers;
    for (const auto& [step, aer] : it->second) aers.push_back(aer);
    scored.score[set] = RunScore(aers);
  }
  return scored;
}

// numpy's mean and std (ddof = 0)
std::pair<double, double> MeanStd(const std::vector<double>& values) {
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double var = 0.0;
  for (double v : values) var += (v - mean) * (v - mean);
  return {mean, std::sqrt(var / static_cast<double>(values.size()))};
}

// The samples of a run's last evaluation that has any: its training set's (the contexts the
// encoder was trained on, as the paper's §5.5 analyses), or the first set taken otherwise.
const results::RepresentationSamples& LastRepresentation(const results::RunResult& run) {
  const results::RepresentationSamples* chosen = &run.representations(0);
  for (const results::RepresentationSamples& s : run.representations()) {
    const bool later = s.step() > chosen->step();
    const bool train_of_same_step = s.step() == chosen->step() &&
                                    s.set() == results::CONTEXT_SET_TRAIN &&
                                    chosen->set() != results::CONTEXT_SET_TRAIN;
    if (later || train_of_same_step) chosen = &s;
  }
  return *chosen;
}

absl::Status AddRepresentation(const results::RunResult& run, const ReportOptions& options,
                               bool want_tsne, std::vector<double>& r2_out, ProbeRow& per_context,
                               std::vector<TsnePoint>& tsne_out) {
  const results::RepresentationSamples& samples = LastRepresentation(run);
  const int z_dim = samples.z_dim();
  const int n = samples.context_index_size();
  if (z_dim <= 0 || n == 0 || static_cast<int64_t>(samples.z_size()) != int64_t{n} * z_dim) {
    return absl::InvalidArgumentError(absl::StrCat(
        "run ", RunName(run), ": representation has z_dim ", z_dim, ", ", samples.z_size(),
        " z values and ", n, " context indices; expected z_dim > 0 and z = num_samples * z_dim"));
  }
  const int context_dim = samples.context_names_size();
  if (static_cast<int64_t>(samples.context_values_size()) != int64_t{n} * context_dim) {
    return absl::InvalidArgumentError(absl::StrCat(
        "run ", RunName(run), ": representation has ", samples.context_values_size(),
        " context values; expected num_samples * context_dim = ", n, " * ", context_dim));
  }
  Eigen::MatrixXd z(n, z_dim);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < z_dim; ++d) z(i, d) = samples.z(i * z_dim + d);
  }
  if (context_dim > 0) {
    Eigen::MatrixXd context(n, context_dim);
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < context_dim; ++d)
        context(i, d) = samples.context_values(i * context_dim + d);
    }
    absl::StatusOr<LinearProbe> probe = LinearProbeR2(z, context);
    if (!probe.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("run ", RunName(run), ": ", probe.status().message()));
    }
    r2_out.push_back(probe->r2);
    const std::vector<std::string> names(samples.context_names().begin(),
                                         samples.context_names().end());
    if (per_context.context_names.empty()) {
      per_context.context_names = names;
      per_context.r2_per_context.assign(names.size(), 0.0);
    } else if (per_context.context_names != names) {
      return absl::InvalidArgumentError(absl::StrCat(
          "run ", RunName(run), ": its representation's context dimensions (",
          absl::StrJoin(names, ", "), ") are not those of the other runs of its env and method (",
          absl::StrJoin(per_context.context_names, ", "), ")"));
    }
    // summed here, averaged over the runs by the caller
    for (size_t d = 0; d < names.size(); ++d)
      per_context.r2_per_context[d] += probe->r2_per_output[d];
  }
  if (want_tsne && options.tsne_max_points > 0) {
    const int stride = (n + options.tsne_max_points - 1) / options.tsne_max_points;
    std::vector<int> rows;
    for (int i = 0; i < n; i += stride) rows.push_back(i);
    Eigen::MatrixXd subset(static_cast<Eigen::Index>(rows.size()), z_dim);
    for (size_t k = 0; k < rows.size(); ++k)
      subset.row(static_cast<Eigen::Index>(k)) = z.row(rows[k]);
    TsneOptions tsne_options;
    tsne_options.seed = options.tsne_seed;
    tsne_options.num_threads = options.tsne_threads;
    // small runs: keep the perplexity valid
    tsne_options.perplexity = std::min(tsne_options.perplexity,
                                       std::max(1.0, (static_cast<double>(rows.size()) - 1) / 3.0));
    absl::StatusOr<Eigen::MatrixXd> embedding = Tsne(subset, tsne_options);
    if (!embedding.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat("run ", RunName(run), ": ", embedding.status().message()));
    }
    for (size_t k = 0; k < rows.size(); ++k) {
      TsnePoint point;
      point.env = run.env();
      point.method = run.method();
      point.seed = run.seed();
      point.x = (*embedding)(static_cast<Eigen::Index>(k), 0);
      point.y = (*embedding)(static_cast<Eigen::Index>(k), 1);
      point.context_index = samples.context_index(rows[k]);
      tsne_out.push_back(point);
    }
  }
  return absl::OkStatus();
}

// ---- file formatting ----

std::string Num(double v) { return CsvNumber(v); }

// The runs a table rests on, by (env, method, seed).
using RunKeys = std::set<std::tuple<std::string, std::string, int64_t>>;

std::function<bool(const RunSetup&)> In(const RunKeys& keys) {
  return [&keys](const RunSetup& run) { return keys.count({run.env, run.method, run.seed}) > 0; };
}

std::string AerMarkdown(const Report& report) {
  std::map<std::tuple<std::string, std::string, std::string>, const AerRow*> cells;
  for (const AerRow& row : report.aer) cells[{row.env, row.method, row.set}] = &row;
  std::string md =
      "# AER (paper Table 2)\n\n" + SetupLine(report.setup, [](const RunSetup&) { return true; }) +
      "\n\nMean ± std over seeds of each run's score (max of the last two "
      "evaluations). Bold: within 99% of the best in the row. *Norm. Mean*: mean over envs of "
      "the min-max normalised mean.\n";
  std::vector<std::string> sets;
  for (results::ContextSet set : PaperContextSets()) sets.push_back(ContextSetName(set));
  sets.push_back("all");
  for (const std::string& set : sets) {
    absl::StrAppend(&md, "\n## ", set, "\n\n");
    std::vector<std::string> header = {"Env"};
    header.insert(header.end(), report.methods.begin(), report.methods.end());
    md += MarkdownHeader(header);
    std::map<std::string, std::vector<double>> normalised;
    for (const std::string& env : report.envs) {
      double best = -std::numeric_limits<double>::infinity();
      for (const std::string& method : report.methods) {
        auto it = cells.find({env, method, set});
        if (it != cells.end()) best = std::max(best, it->second->mean);
      }
      std::vector<std::string> row = {env};
      for (const std::string& method : report.methods) {
        auto it = cells.find({env, method, set});
        if (it == cells.end()) {
          row.push_back("–");
          continue;
        }
        std::string cell = absl::StrFormat("%.1f ± %.1f", it->second->mean, it->second->std);
        if (it->second->mean >= 0.99 * best) cell = absl::StrCat("**", cell, "**");
        row.push_back(cell);
        normalised[method].push_back(Normalize(it->second->mean, *BoundsForEnv(env)));
      }
      md += MarkdownRow(row);
    }
    std::vector<std::string> row = {"*Norm. Mean*"};
    double best = -std::numeric_limits<double>::infinity();
    for (const std::string& method : report.methods) {
      if (!normalised[method].empty()) best = std::max(best, MeanStd(normalised[method]).first);
    }
    for (const std::string& method : report.methods) {
      if (normalised[method].empty()) {
        row.push_back("–");
        continue;
      }
      const double mean = MeanStd(normalised[method]).first;
      std::string cell = absl::StrFormat("%.2f", mean);
      if (mean >= 0.99 * best) cell = absl::StrCat("**", cell, "**");
      row.push_back(cell);
    }
    md += MarkdownRow(row);
  }
  return md;
}

IndexContents IndexFor(const Report& report, const ReportSources& sources,
                       const std::vector<std::string>& warnings) {
  IndexContents index;
  index.title =
      absl::StrCat("Report on ", report.runs.size(), report.runs.size() == 1 ? " run" : " runs",
                   ": ", report.envs.size(), report.envs.size() == 1 ? " env" : " envs", " × ",
                   report.methods.size(), report.methods.size() == 1 ? " method" : " methods");
  index.results_dirs = sources.results_dirs;
  index.num_skipped = sources.num_skipped;
  index.setup = &report.setup;
  index.warnings = warnings;
  index.runs_with_diagnostics = static_cast<int>(report.diagnostics.size());
  index.runs_without_diagnostics = report.runs_without_diagnostics;
  TablesFilled filled;
  filled.iqm = !report.iqm.empty();
  filled.representation = !report.probes.empty();
  filled.tsne = !report.tsne.empty();
  filled.profiles = !report.profiles.empty();
  filled.diagnostics = !report.diagnostics.empty();
  index.tables = ReportTables(filled);
  if (!sources.results_dirs.empty()) {
    index.tables.push_back(
        {"skipped.txt", "", "the files of the results directories not taken as runs, and why"});
  }
  for (const auto& [file, description] : sources.extra_files) {
    index.tables.push_back({file, "", description});
  }
  return index;
}

}  // namespace

absl::StatusOr<Report> BuildReport(absl::Span<const results::RunResult> runs,
                                   const ReportOptions& options) {
  if (runs.empty()) return absl::InvalidArgumentError("no complete runs to report on");
  if (options.profile_thresholds < 0 || options.profile_thresholds == 1) {
    return absl::InvalidArgumentError(absl::StrCat("profile_thresholds is ",
                                                   options.profile_thresholds,
                                                   "; expected 0 (no profiles) or >= 2"));
  }
  Report report;

  // env -> method -> scored runs (by seed)
  std::map<std::string, std::map<std::string, std::vector<ScoredRun>>> grid;
  std::vector<std::string> methods;
  std::set<std::string> envs;
  for (const results::RunResult& run : runs) {
    CTXRL_RETURN_IF_ERROR(BoundsForEnv(run.env()).status());
    CTXRL_ASSIGN_OR_RETURN(ScoredRun scored, ScoreRun(run));
    grid[run.env()][run.method()].push_back(std::move(scored));
    methods.push_back(run.method());
    envs.insert(run.env());
  }
  report.methods = OrderMethods(methods);
  for (const std::string& env : KnownEnvs()) {
    if (envs.count(env) > 0) report.envs.push_back(env);
  }
  for (auto& [env, by_method] : grid) {
    for (auto& [method, scored] : by_method) {
      std::sort(scored.begin(), scored.end(),
                [](const ScoredRun& a, const ScoredRun& b) { return a.seed < b.seed; });
    }
  }
  report.setup = DescribeSetup(runs, report.envs, report.methods);
  report.evidence_warnings = report.setup.warnings;

  // Table 2 and learning curves
  for (const std::string& env : report.envs) {
    for (const std::string& method : report.methods) {
      auto it = grid[env].find(method);
      if (it == grid[env].end()) continue;
      const std::vector<ScoredRun>& scored = it->second;
      std::vector<const results::RunResult*> cell_runs;
      for (const ScoredRun& run : scored) cell_runs.push_back(run.run);
      for (HeatmapRow& row : ContextHeatmap(cell_runs)) report.heatmap.push_back(std::move(row));
      for (const results::RunResult* run : cell_runs) {
        absl::StatusOr<bool> has = ReadDiagnostics(*run, report.diagnostics);
        if (!has.ok()) {
          report.evidence_warnings.push_back(
              absl::StrCat(has.status().message(), ": left out of diagnostics.csv"));
        }
        if (!has.ok() || !*has) ++report.runs_without_diagnostics;
      }
      double mean_of_means = 0.0;
      double mean_of_stds = 0.0;
      for (results::ContextSet set : PaperContextSets()) {
        std::vector<double> scores;
        std::map<int64_t, std::vector<double>> by_step;
        for (const ScoredRun& run : scored) {
          scores.push_back(run.score.at(set));
          for (const auto& [step, aer] : run.aer_by_step.at(set)) by_step[step].push_back(aer);
        }
        const auto [mean, std] = MeanStd(scores);
        report.aer.push_back(
            {env, method, ContextSetName(set), mean, std, static_cast<int>(scores.size())});
        mean_of_means += mean / 3.0;
        mean_of_stds += std / 3.0;
        for (const auto& [step, aers] : by_step) {
          const auto [curve_mean, curve_std] = MeanStd(aers);
          report.curves.push_back({env, method, ContextSetName(set), step, curve_mean, curve_std,
                                   static_cast<int>(aers.size())});
        }
      }
      // the reference's "all": mean over sets of the per-set mean and std
      report.aer.push_back(
          {env, method, "all", mean_of_means, mean_of_stds, static_cast<int>(scored.size())});
    }
  }

  // tasks for IQM / POI: envs on which every method has runs
  std::vector<std::string> tasks;
  for (const std::string& env : report.envs) {
    std::vector<std::string> missing;
    for (const std::string& method : report.methods) {
      if (grid[env].count(method) == 0) missing.push_back(method);
    }
    if (missing.empty()) {
      tasks.push_back(env);
    } else {
      report.warnings.push_back(absl::StrCat("env ", env, " left out of IQM and POI: no runs of ",
                                             absl::StrJoin(missing, ", ")));
    }
  }
  std::map<std::string, size_t> iqm_rows;  // method -> seeds per env in IQM and POI
  if (!tasks.empty()) {
    // normalised score matrices [seeds, tasks] per method and set
    std::map<std::pair<std::string, results::ContextSet>, ScoreMatrix> matrices;
    for (const std::string& method : report.methods) {
      size_t rows = SIZE_MAX;
      for (const std::string& env : tasks) rows = std::min(rows, grid[env][method].size());
      iqm_rows[method] = rows;
      for (const std::string& env : tasks) {
        if (grid[env][method].size() > rows) {
          report.warnings.push_back(absl::StrCat(
              "method ", method, " on ", env, ": ", grid[env][method].size(),
              " seeds, only the lowest ", rows, " used so every env has the same number of runs"));
        }
      }
      for (results::ContextSet set : PaperContextSets()) {
        ScoreMatrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(tasks.size()));
        for (size_t t = 0; t < tasks.size(); ++t) {
          const NormalizationBounds bounds = *BoundsForEnv(tasks[t]);
          for (size_t r = 0; r < rows; ++r) {
            m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(t)) =
                Normalize(grid[tasks[t]][method][r].score.at(set), bounds);
          }
        }
        matrices[{method, set}] = std::move(m);
      }
    }
    // an interval over fewer than 3 seeds per env says little (over 1, nothing)
    std::map<size_t, std::vector<std::string>> few_seeds;
    for (const std::string& method : report.methods) {
      if (iqm_rows[method] < 3) few_seeds[iqm_rows[method]].push_back(method);
    }
    for (const auto& [rows, methods_with_few] : few_seeds) {
      report.evidence_warnings.push_back(absl::StrCat(
          "IQM, POI and performance profiles of ", absl::StrJoin(methods_with_few, ", "),
          " rest on ", rows, rows == 1 ? " seed" : " seeds", " per env (fewer than 3): ",
          rows == 1 ? "their intervals collapse to the point, since a bootstrap of one run "
                      "cannot vary, and say nothing of the spread over seeds"
                    : "their bootstrap intervals resample so few runs that they understate "
                      "the spread over seeds"));
    }
    const std::vector<double> taus = options.profile_thresholds > 0
                                         ? ProfileThresholds(options.profile_thresholds)
                                         : std::vector<double>{};
    for (results::ContextSet set : PaperContextSets()) {
      for (size_t mi = 0; mi < report.methods.size(); ++mi) {
        const std::string& method = report.methods[mi];
        const ScoreMatrix& m = matrices[{method, set}];
        BootstrapOptions bootstrap = options.bootstrap;
        bootstrap.seed = IntervalSeed(options.bootstrap.seed, {"iqm", ContextSetName(set), method});
        IqmRow row;
        row.set = ContextSetName(set);
        row.method = method;
        row.iqm = StratifiedBootstrapCi(m, Iqm, bootstrap);
        row.median = Median(m);
        row.mean = Mean(m);
        row.optimality_gap = OptimalityGap(m);
        row.num_runs = static_cast<int>(m.rows());
        row.num_envs = static_cast<int>(m.cols());
        report.iqm.push_back(row);
        if (!taus.empty()) {
          BootstrapOptions profile_bootstrap = options.bootstrap;
          profile_bootstrap.seed =
              IntervalSeed(options.bootstrap.seed, {"profile", ContextSetName(set), method});
          for (ProfileRow& profile :
               PerformanceProfile(ContextSetName(set), method, m, taus, profile_bootstrap)) {
            report.profiles.push_back(std::move(profile));
          }
        }
      }
      for (size_t xi = 0; xi < report.methods.size(); ++xi) {
        for (size_t yi = 0; yi < report.methods.size(); ++yi) {
          if (xi == yi) continue;
          BootstrapOptions bootstrap = options.bootstrap;
          bootstrap.seed =
              IntervalSeed(options.bootstrap.seed,
                           {"poi", ContextSetName(set), report.methods[xi], report.methods[yi]});
          PoiRow row;
          row.set = ContextSetName(set);
          row.method_x = report.methods[xi];
          row.method_y = report.methods[yi];
          row.poi = ProbabilityOfImprovementCi(matrices[{report.methods[xi], set}],
                                               matrices[{report.methods[yi], set}], bootstrap);
          report.poi.push_back(row);
        }
      }
    }
  }

  // representation analysis
  for (const std::string& env : report.envs) {
    for (const std::string& method : report.methods) {
      auto it = grid[env].find(method);
      if (it == grid[env].end()) continue;
      std::vector<double> r2;
      ProbeRow row;
      bool tsne_done = false;
      for (const ScoredRun& scored : it->second) {
        if (scored.run->representations_size() == 0) continue;
        CTXRL_RETURN_IF_ERROR(
            AddRepresentation(*scored.run, options, !tsne_done, r2, row, report.tsne));
        tsne_done = true;
      }
      if (!r2.empty()) {
        row.env = env;
        row.method = method;
        std::tie(row.r2_mean, row.r2_std) = MeanStd(r2);
        row.num_runs = static_cast<int>(r2.size());
        for (double& sum : row.r2_per_context) sum /= static_cast<double>(r2.size());
        report.probes.push_back(row);
      }
    }
  }
  // which runs each table used
  const std::set<std::string> iqm_envs(tasks.begin(), tasks.end());
  for (const std::string& env : report.envs) {
    for (const std::string& method : report.methods) {
      auto it = grid[env].find(method);
      if (it == grid[env].end()) continue;
      for (size_t i = 0; i < it->second.size(); ++i) {
        const ScoredRun& scored = it->second[i];
        UsedRun used;
        used.env = env;
        used.method = method;
        used.seed = scored.seed;
        used.score_train = scored.score.at(results::CONTEXT_SET_TRAIN);
        used.score_eval_in = scored.score.at(results::CONTEXT_SET_EVAL_IN);
        used.score_eval_out = scored.score.at(results::CONTEXT_SET_EVAL_OUT);
        used.in_iqm_poi = iqm_envs.count(env) > 0 && i < iqm_rows[method];
        used.in_representation = scored.run->representations_size() > 0;
        report.runs.push_back(used);
      }
    }
  }
  return report;
}

absl::Status WriteReport(const Report& report, const std::string& out_dir) {
  return WriteReport(report, out_dir, ReportSources{});
}

absl::Status WriteReport(const Report& report, const std::string& out_dir,
                         const ReportSources& sources) {
  auto path = [&](absl::string_view name) { return absl::StrCat(out_dir, "/", name); };
  RunKeys iqm_runs, representation_runs;
  for (const UsedRun& run : report.runs) {
    if (run.in_iqm_poi) iqm_runs.insert({run.env, run.method, run.seed});
    if (run.in_representation) representation_runs.insert({run.env, run.method, run.seed});
  }
  const std::string iqm_line = SetupLine(report.setup, In(iqm_runs));

  std::string aer_csv = "env,method,set,mean,std,num_seeds\n";
  for (const AerRow& r : report.aer) {
    absl::StrAppend(&aer_csv, CsvField(r.env), ",", CsvField(r.method), ",", r.set, ",",
                    Num(r.mean), ",", Num(r.std), ",", r.num_seeds, "\n");
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("aer.csv"), aer_csv));
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("aer.md"), AerMarkdown(report)));

  std::string iqm_csv =
      "set,method,iqm,iqm_lower,iqm_upper,median,mean,optimality_gap,num_runs,num_envs\n";
  std::string iqm_md = "# IQM of normalised scores (paper Fig. 2)\n\n" + iqm_line +
                       "\n\n95% stratified-bootstrap percentile CIs.\n\n" +
                       MarkdownHeader({"Set", "Method", "IQM", "95% CI", "Median", "Mean",
                                       "Optimality gap", "Runs × envs"});
  for (const IqmRow& r : report.iqm) {
    absl::StrAppend(&iqm_csv, r.set, ",", CsvField(r.method), ",", Num(r.iqm.point), ",",
                    Num(r.iqm.lower), ",", Num(r.iqm.upper), ",", Num(r.median), ",", Num(r.mean),
                    ",", Num(r.optimality_gap), ",", r.num_runs, ",", r.num_envs, "\n");
    iqm_md += MarkdownRow({r.set, r.method, absl::StrFormat("%.3f", r.iqm.point),
                           absl::StrFormat("[%.3f, %.3f]", r.iqm.lower, r.iqm.upper),
                           absl::StrFormat("%.3f", r.median), absl::StrFormat("%.3f", r.mean),
                           absl::StrFormat("%.3f", r.optimality_gap),
                           absl::StrCat(r.num_runs, " × ", r.num_envs)});
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("iqm.csv"), iqm_csv));
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("iqm.md"), iqm_md));

  std::string runs_csv =
      "env,method,seed,score_train,score_eval_in,score_eval_out,table2_and_curves,iqm_and_poi,"
      "representation\n";
  for (const UsedRun& r : report.runs) {
    absl::StrAppend(&runs_csv, CsvField(r.env), ",", CsvField(r.method), ",", r.seed, ",",
                    Num(r.score_train), ",", Num(r.score_eval_in), ",", Num(r.score_eval_out),
                    ",1,", r.in_iqm_poi ? 1 : 0, ",", r.in_representation ? 1 : 0, "\n");
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("runs.csv"), runs_csv));

  std::string poi_csv = "set,method_x,method_y,poi,poi_lower,poi_upper\n";
  std::map<std::tuple<std::string, std::string, std::string>, const PoiRow*> poi_cells;
  for (const PoiRow& r : report.poi) {
    absl::StrAppend(&poi_csv, r.set, ",", CsvField(r.method_x), ",", CsvField(r.method_y), ",",
                    Num(r.poi.point), ",", Num(r.poi.lower), ",", Num(r.poi.upper), "\n");
    poi_cells[{r.set, r.method_x, r.method_y}] = &r;
  }
  std::string poi_md = "# Probability of improvement P(row > column)\n\n" + iqm_line +
                       "\n\nMann-Whitney U / (n m) per env, averaged "
                       "over envs; 95% stratified independent bootstrap CIs.\n";
  for (results::ContextSet set : PaperContextSets()) {
    const std::string name = ContextSetName(set);
    absl::StrAppend(&poi_md, "\n## ", name, "\n\n");
    std::vector<std::string> header = {"X \\ Y"};
    header.insert(header.end(), report.methods.begin(), report.methods.end());
    poi_md += MarkdownHeader(header);
    for (const std::string& x : report.methods) {
      std::vector<std::string> row = {x};
      for (const std::string& y : report.methods) {
        auto it = poi_cells.find({name, x, y});
        row.push_back(it == poi_cells.end()
                          ? "–"
                          : absl::StrFormat("%.2f [%.2f, %.2f]", it->second->poi.point,
                                            it->second->poi.lower, it->second->poi.upper));
      }
      poi_md += MarkdownRow(row);
    }
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("poi.csv"), poi_csv));
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("poi.md"), poi_md));

  std::string curves_csv = "env,method,set,step,mean,std,num_seeds\n";
  for (const CurveRow& r : report.curves) {
    absl::StrAppend(&curves_csv, CsvField(r.env), ",", CsvField(r.method), ",", r.set, ",", r.step,
                    ",", Num(r.mean), ",", Num(r.std), ",", r.num_seeds, "\n");
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("learning_curves.csv"), curves_csv));

  std::string probe_csv = "env,method,r2_mean,r2_std,num_runs,r2_per_context\n";
  std::string probe_md =
      "# Linear-probe R² from z to the true context (paper §5.5)\n\n" +
      (representation_runs.empty() ? std::string("No run carries z samples.")
                                   : SetupLine(report.setup, In(representation_runs))) +
      "\n\n" +
      MarkdownHeader({"Env", "Method", "R² (mean ± std)", "Runs", "R² per context dimension"});
  for (const ProbeRow& r : report.probes) {
    std::vector<std::string> csv_parts, md_parts;
    for (size_t d = 0; d < r.context_names.size(); ++d) {
      csv_parts.push_back(absl::StrCat(r.context_names[d], "=", Num(r.r2_per_context[d])));
      md_parts.push_back(absl::StrFormat("%s %.3f", r.context_names[d], r.r2_per_context[d]));
    }
    absl::StrAppend(&probe_csv, CsvField(r.env), ",", CsvField(r.method), ",", Num(r.r2_mean), ",",
                    Num(r.r2_std), ",", r.num_runs, ",", CsvField(absl::StrJoin(csv_parts, ";")),
                    "\n");
    probe_md += MarkdownRow({r.env, r.method, absl::StrFormat("%.3f ± %.3f", r.r2_mean, r.r2_std),
                             absl::StrCat(r.num_runs), absl::StrJoin(md_parts, ", ")});
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("representation.csv"), probe_csv));
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("representation.md"), probe_md));

  std::string tsne_csv = "env,method,seed,x,y,context_index\n";
  for (const TsnePoint& p : report.tsne) {
    absl::StrAppend(&tsne_csv, CsvField(p.env), ",", CsvField(p.method), ",", p.seed, ",", Num(p.x),
                    ",", Num(p.y), ",", p.context_index, "\n");
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("tsne.csv"), tsne_csv));

  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("heatmap.csv"), HeatmapCsv(report.heatmap)));
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("profiles.csv"), ProfilesCsv(report.profiles)));
  CTXRL_RETURN_IF_ERROR(
      WriteFileAtomically(path("diagnostics.csv"), DiagnosticsCsv(report.diagnostics)));

  std::vector<std::string> all_warnings = report.warnings;
  all_warnings.insert(all_warnings.end(), report.evidence_warnings.begin(),
                      report.evidence_warnings.end());
  std::string warnings;
  for (const std::string& w : all_warnings) absl::StrAppend(&warnings, w, "\n");
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path("warnings.txt"), warnings));
  return WriteFileAtomically(path("index.md"),
                             IndexMarkdown(IndexFor(report, sources, all_warnings)));
}

}  // namespace ctxrl::eval
