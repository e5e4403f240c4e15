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
#include "eval/report_table.h"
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

// ---- the runs, by cell ----

// The scored runs of each env x method that has any, each cell's runs by seed.
struct RunGrid {
  std::vector<std::string> envs;     // in KnownEnvs() order
  std::vector<std::string> methods;  // in OrderMethods order
  std::map<std::string, std::map<std::string, std::vector<ScoredRun>>> runs;  // env, method

  // The runs of (env, method), nullptr if it has none.
  const std::vector<ScoredRun>* Find(const std::string& env, const std::string& method) const {
    auto by_method = runs.find(env);
    if (by_method == runs.end()) return nullptr;
    auto cell = by_method->second.find(method);
    return cell == by_method->second.end() ? nullptr : &cell->second;
  }
};

// One env x method that has runs.
struct Cell {
  const std::string& env;
  const std::string& method;
  const std::vector<ScoredRun>& runs;  // by seed
};

// The cells that have runs, env-major in the report's order: the order of every table's rows.
std::vector<Cell> Cells(const RunGrid& grid) {
  std::vector<Cell> cells;
  for (const std::string& env : grid.envs) {
    for (const std::string& method : grid.methods) {
      if (const std::vector<ScoredRun>* runs = grid.Find(env, method)) {
        cells.push_back({env, method, *runs});
      }
    }
  }
  return cells;
}

absl::Status ValidateInputs(absl::Span<const results::RunResult> runs,
                            const ReportOptions& options) {
  if (runs.empty()) return absl::InvalidArgumentError("no complete runs to report on");
  if (options.profile_thresholds < 0 || options.profile_thresholds == 1) {
    return absl::InvalidArgumentError(absl::StrCat("profile_thresholds is ",
                                                   options.profile_thresholds,
                                                   "; expected 0 (no profiles) or >= 2"));
  }
  return absl::OkStatus();
}

// Errors as BuildReport's for an unknown env and a malformed evaluation, first run first.
absl::StatusOr<RunGrid> ScoreRuns(absl::Span<const results::RunResult> runs) {
  RunGrid grid;
  std::vector<std::string> methods;
  std::set<std::string> envs;
  for (const results::RunResult& run : runs) {
    CTXRL_RETURN_IF_ERROR(BoundsForEnv(run.env()).status());
    CTXRL_ASSIGN_OR_RETURN(ScoredRun scored, ScoreRun(run));
    grid.runs[run.env()][run.method()].push_back(std::move(scored));
    methods.push_back(run.method());
    envs.insert(run.env());
  }
  grid.methods = OrderMethods(methods);
  for (const std::string& env : KnownEnvs()) {
    if (envs.count(env) > 0) grid.envs.push_back(env);
  }
  for (auto& [env, by_method] : grid.runs) {
    for (auto& [method, scored] : by_method) {
      std::sort(scored.begin(), scored.end(),
                [](const ScoredRun& a, const ScoredRun& b) { return a.seed < b.seed; });
    }
  }
  return grid;
}

std::vector<const results::RunResult*> RunsOf(const Cell& cell) {
  std::vector<const results::RunResult*> runs;
  for (const ScoredRun& scored : cell.runs) runs.push_back(scored.run);
  return runs;
}

// ---- the tables ----

// Table 2: per cell, each set's mean and std over seeds of the run scores, then "all".
std::vector<AerRow> AerTable(const RunGrid& grid) {
  std::vector<AerRow> rows;
  for (const Cell& cell : Cells(grid)) {
    double mean_of_means = 0.0;
    double mean_of_stds = 0.0;
    for (results::ContextSet set : PaperContextSets()) {
      std::vector<double> scores;
      for (const ScoredRun& run : cell.runs) scores.push_back(run.score.at(set));
      const auto [mean, std] = MeanStd(scores);
      rows.push_back(
          {cell.env, cell.method, ContextSetName(set), mean, std, static_cast<int>(scores.size())});
      mean_of_means += mean / 3.0;
      mean_of_stds += std / 3.0;
    }
    // the reference's "all": mean over sets of the per-set mean and std
    rows.push_back({cell.env, cell.method, "all", mean_of_means, mean_of_stds,
                    static_cast<int>(cell.runs.size())});
  }
  return rows;
}

// Per cell and set, the AER's mean and std over the seeds evaluated at each step.
std::vector<CurveRow> LearningCurves(const RunGrid& grid) {
  std::vector<CurveRow> rows;
  for (const Cell& cell : Cells(grid)) {
    for (results::ContextSet set : PaperContextSets()) {
      std::map<int64_t, std::vector<double>> by_step;
      for (const ScoredRun& run : cell.runs) {
        for (const auto& [step, aer] : run.aer_by_step.at(set)) by_step[step].push_back(aer);
      }
      for (const auto& [step, aers] : by_step) {
        const auto [mean, std] = MeanStd(aers);
        rows.push_back({cell.env, cell.method, ContextSetName(set), step, mean, std,
                        static_cast<int>(aers.size())});
      }
    }
  }
  return rows;
}

std::vector<HeatmapRow> Heatmap(const RunGrid& grid) {
  std::vector<HeatmapRow> rows;
  for (const Cell& cell : Cells(grid)) {
    for (HeatmapRow& row : ContextHeatmap(RunsOf(cell))) rows.push_back(std::move(row));
  }
  return rows;
}

// Fills report.diagnostics and runs_without_diagnostics; a run's malformed diagnostics are an
// evidence warning.
void AddDiagnostics(const RunGrid& grid, Report& report) {
  for (const Cell& cell : Cells(grid)) {
    for (const results::RunResult* run : RunsOf(cell)) {
      absl::StatusOr<bool> has = ReadDiagnostics(*run, report.diagnostics);
      if (!has.ok()) {
        report.evidence_warnings.push_back(
            absl::StrCat(has.status().message(), ": left out of diagnostics.csv"));
      }
      if (!has.ok() || !*has) ++report.runs_without_diagnostics;
    }
  }
}

// What IQM, POI and the performance profiles rest on.
struct IqmScores {
  // The envs on which every method has runs.
  std::vector<std::string> tasks;
  // Per method, the seeds taken on each task: the lowest, as many as its fewest on any task.
  std::map<std::string, size_t> seeds_per_task;
  // Per method and set, the normalised run scores [seeds_per_task, tasks].
  std::map<std::pair<std::string, results::ContextSet>, ScoreMatrix> matrices;
};

// Appends to `warnings` each env left out and each method whose seeds were cut.
IqmScores NormalisedScores(const RunGrid& grid, std::vector<std::string>& warnings) {
  IqmScores scores;
  for (const std::string& env : grid.envs) {
    std::vector<std::string> missing;
    for (const std::string& method : grid.methods) {
      if (grid.Find(env, method) == nullptr) missing.push_back(method);
    }
    if (missing.empty()) {
      scores.tasks.push_back(env);
    } else {
      warnings.push_back(absl::StrCat("env ", env, " left out of IQM and POI: no runs of ",
                                      absl::StrJoin(missing, ", ")));
    }
  }
  if (scores.tasks.empty()) return scores;
  for (const std::string& method : grid.methods) {
    size_t rows = SIZE_MAX;
    for (const std::string& env : scores.tasks)
      rows = std::min(rows, grid.Find(env, method)->size());
    scores.seeds_per_task[method] = rows;
    for (const std::string& env : scores.tasks) {
      const size_t seeds = grid.Find(env, method)->size();
      if (seeds > rows) {
        warnings.push_back(absl::StrCat("method ", method, " on ", env, ": ", seeds,
                                        " seeds, only the lowest ", rows,
                                        " used so every env has the same number of runs"));
      }
    }
    for (results::ContextSet set : PaperContextSets()) {
      ScoreMatrix m(static_cast<Eigen::Index>(rows),
                    static_cast<Eigen::Index>(scores.tasks.size()));
      for (size_t t = 0; t < scores.tasks.size(); ++t) {
        const NormalizationBounds bounds = *BoundsForEnv(scores.tasks[t]);
        const std::vector<ScoredRun>& runs = *grid.Find(scores.tasks[t], method);
        for (size_t r = 0; r < rows; ++r) {
          m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(t)) =
              Normalize(runs[r].score.at(set), bounds);
        }
      }
      scores.matrices[{method, set}] = std::move(m);
    }
  }
  return scores;
}

// An interval over fewer than 3 seeds per env says little (over 1, nothing): one warning per
// seed count below 3, naming its methods.
std::vector<std::string> FewSeedsWarnings(const std::vector<std::string>& methods,
                                          const IqmScores& scores) {
  std::map<size_t, std::vector<std::string>> few_seeds;
  for (const std::string& method : methods) {
    auto it = scores.seeds_per_task.find(method);
    if (it != scores.seeds_per_task.end() && it->second < 3) {
      few_seeds[it->second].push_back(method);
    }
  }
  std::vector<std::string> warnings;
  for (const auto& [rows, methods_with_few] : few_seeds) {
    warnings.push_back(absl::StrCat(
        "IQM, POI and performance profiles of ", absl::StrJoin(methods_with_few, ", "), " rest on ",
        rows, rows == 1 ? " seed" : " seeds", " per env (fewer than 3): ",
        rows == 1 ? "their intervals collapse to the point, since a bootstrap of one run "
                    "cannot vary, and say nothing of the spread over seeds"
                  : "their bootstrap intervals resample so few runs that they understate "
                    "the spread over seeds"));
  }
  return warnings;
}

// `options.bootstrap` seeded for the interval named by `parts`.
BootstrapOptions BootstrapFor(const ReportOptions& options,
                              std::initializer_list<absl::string_view> parts) {
  BootstrapOptions bootstrap = options.bootstrap;
  bootstrap.seed = IntervalSeed(options.bootstrap.seed, parts);
  return bootstrap;
}

// Fig. 2: per set and method, the IQM with its CI, median, mean and optimality gap.
std::vector<IqmRow> IqmTable(const std::vector<std::string>& methods, const IqmScores& scores,
                             const ReportOptions& options) {
  std::vector<IqmRow> rows;
  if (scores.tasks.empty()) return rows;
  for (results::ContextSet set : PaperContextSets()) {
    for (const std::string& method : methods) {
      const ScoreMatrix& m = scores.matrices.at({method, set});
      IqmRow row;
      row.set = ContextSetName(set);
      row.method = method;
      row.iqm = StratifiedBootstrapCi(m, Iqm, BootstrapFor(options, {"iqm", row.set, method}));
      row.median = Median(m);
      row.mean = Mean(m);
      row.optimality_gap = OptimalityGap(m);
      row.num_runs = static_cast<int>(m.rows());
      row.num_envs = static_cast<int>(m.cols());
      rows.push_back(row);
    }
  }
  return rows;
}

// Per set and method, the fraction of runs above each threshold, with its band.
std::vector<ProfileRow> ProfilesFigure(const std::vector<std::string>& methods,
                                       const IqmScores& scores, const ReportOptions& options) {
  std::vector<ProfileRow> rows;
  if (scores.tasks.empty() || options.profile_thresholds == 0) return rows;
  const std::vector<double> taus = ProfileThresholds(options.profile_thresholds);
  for (results::ContextSet set : PaperContextSets()) {
    const std::string name = ContextSetName(set);
    for (const std::string& method : methods) {
      for (ProfileRow& row :
           PerformanceProfile(name, method, scores.matrices.at({method, set}), taus,
                              BootstrapFor(options, {"profile", name, method}))) {
        rows.push_back(std::move(row));
      }
    }
  }
  return rows;
}

// Per set, P(x > y) for every ordered pair of different methods.
std::vector<PoiRow> PoiTable(const std::vector<std::string>& methods, const IqmScores& scores,
                             const ReportOptions& options) {
  std::vector<PoiRow> rows;
  if (scores.tasks.empty()) return rows;
  for (results::ContextSet set : PaperContextSets()) {
    for (const std::string& x : methods) {
      for (const std::string& y : methods) {
        if (x == y) continue;
        PoiRow row;
        row.set = ContextSetName(set);
        row.method_x = x;
        row.method_y = y;
        row.poi =
            ProbabilityOfImprovementCi(scores.matrices.at({x, set}), scores.matrices.at({y, set}),
                                       BootstrapFor(options, {"poi", row.set, x, y}));
        rows.push_back(row);
      }
    }
  }
  return rows;
}

// One run's z samples (LastRepresentation) as matrices.
struct ZSamples {
  const results::RepresentationSamples* samples = nullptr;
  Eigen::MatrixXd z;        // [num_samples, z_dim]
  Eigen::MatrixXd context;  // [num_samples, context_dim]
};

// InvalidArgument, naming the run, if z or the context values do not fill their matrices.
absl::StatusOr<ZSamples> ReadZSamples(const results::RunResult& run) {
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
  ZSamples read;
  read.samples = &samples;
  read.z.resize(n, z_dim);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < z_dim; ++d) read.z(i, d) = samples.z(i * z_dim + d);
  }
  read.context.resize(n, context_dim);
  for (int i = 0; i < n; ++i) {
    for (int d = 0; d < context_dim; ++d) {
      read.context(i, d) = samples.context_values(i * context_dim + d);
    }
  }
  return read;
}

// Adds one run's probe to its cell's `r2` and to the per-dimension sums of `row`. A run without
// context values adds nothing. InvalidArgument if the probe fails or the run's context
// dimensions are not those of the cell's other runs.
absl::Status AddProbe(const results::RunResult& run, const ZSamples& read, std::vector<double>& r2,
                      ProbeRow& row) {
  if (read.context.cols() == 0) return absl::OkStatus();
  absl::StatusOr<LinearProbe> probe = LinearProbeR2(read.z, read.context);
  if (!probe.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("run ", RunName(run), ": ", probe.status().message()));
  }
  r2.push_back(probe->r2);
  const std::vector<std::string> names(read.samples->context_names().begin(),
                                       read.samples->context_names().end());
  if (row.context_names.empty()) {
    row.context_names = names;
    row.r2_per_context.assign(names.size(), 0.0);
  } else if (row.context_names != names) {
    return absl::InvalidArgumentError(absl::StrCat(
        "run ", RunName(run), ": its representation's context dimensions (",
        absl::StrJoin(names, ", "), ") are not those of the other runs of its env and method (",
        absl::StrJoin(row.context_names, ", "), ")"));
  }
  // summed here, averaged over the runs by the caller
  for (size_t d = 0; d < names.size(); ++d) row.r2_per_context[d] += probe->r2_per_output[d];
  return absl::OkStatus();
}

// Appends the t-SNE embedding of at most options.tsne_max_points of the run's z samples (evenly
// strided); none if tsne_max_points is 0. InvalidArgument, naming the run, if t-SNE fails.
absl::Status AddTsne(const results::RunResult& run, const ZSamples& read,
                     const ReportOptions& options, std::vector<TsnePoint>& points) {
  if (options.tsne_max_points <= 0) return absl::OkStatus();
  const int n = static_cast<int>(read.z.rows());
  const int stride = (n + options.tsne_max_points - 1) / options.tsne_max_points;
  std::vector<int> rows;
  for (int i = 0; i < n; i += stride) rows.push_back(i);
  Eigen::MatrixXd subset(static_cast<Eigen::Index>(rows.size()), read.z.cols());
  for (size_t k = 0; k < rows.size(); ++k) {
    subset.row(static_cast<Eigen::Index>(k)) = read.z.row(rows[k]);
  }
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
    point.context_index = read.samples->context_index(rows[k]);
    points.push_back(point);
  }
  return absl::OkStatus();
}

// The representation table (report.probes: per cell, the probe over its runs with z samples)
// and the t-SNE figure (report.tsne: the cell's first such run), in one pass over the runs so
// that a malformed run is reported in run order. Errors as ReadZSamples, AddProbe, AddTsne.
absl::Status AddRepresentation(const RunGrid& grid, const ReportOptions& options, Report& report) {
  for (const Cell& cell : Cells(grid)) {
    std::vector<double> r2;
    ProbeRow row;
    bool tsne_done = false;
    for (const ScoredRun& scored : cell.runs) {
      const results::RunResult& run = *scored.run;
      if (run.representations_size() == 0) continue;
      CTXRL_ASSIGN_OR_RETURN(const ZSamples read, ReadZSamples(run));
      CTXRL_RETURN_IF_ERROR(AddProbe(run, read, r2, row));
      if (!tsne_done) CTXRL_RETURN_IF_ERROR(AddTsne(run, read, options, report.tsne));
      tsne_done = true;
    }
    if (r2.empty()) continue;
    row.env = cell.env;
    row.method = cell.method;
    std::tie(row.r2_mean, row.r2_std) = MeanStd(r2);
    row.num_runs = static_cast<int>(r2.size());
    for (double& sum : row.r2_per_context) sum /= static_cast<double>(r2.size());
    report.probes.push_back(row);
  }
  return absl::OkStatus();
}

// Every run, its scores and the tables it entered.
std::vector<UsedRun> UsedRuns(const RunGrid& grid, const IqmScores& scores) {
  const std::set<std::string> iqm_envs(scores.tasks.begin(), scores.tasks.end());
  std::vector<UsedRun> used;
  for (const Cell& cell : Cells(grid)) {
    for (size_t i = 0; i < cell.runs.size(); ++i) {
      const ScoredRun& scored = cell.runs[i];
      UsedRun run;
      run.env = cell.env;
      run.method = cell.method;
      run.seed = scored.seed;
      run.score_train = scored.score.at(results::CONTEXT_SET_TRAIN);
      run.score_eval_in = scored.score.at(results::CONTEXT_SET_EVAL_IN);
      run.score_eval_out = scored.score.at(results::CONTEXT_SET_EVAL_OUT);
      run.in_iqm_poi = iqm_envs.count(cell.env) > 0 && i < scores.seeds_per_task.at(cell.method);
      run.in_representation = scored.run->representations_size() > 0;
      used.push_back(run);
    }
  }
  return used;
}

// ---- the files ----

// The runs a table rests on, by (env, method, seed).
using RunKeys = std::set<std::tuple<std::string, std::string, int64_t>>;

std::function<bool(const RunSetup&)> In(const RunKeys& keys) {
  return [&keys](const RunSetup& run) { return keys.count({run.env, run.method, run.seed}) > 0; };
}

bool AnyRun(const RunSetup&) { return true; }

// The runs' setup line under a table's title (the IQM's, POI's and profiles' runs).
std::string IqmSetupLine(const Report& report) {
  RunKeys keys;
  for (const UsedRun& run : report.runs) {
    if (run.in_iqm_poi) keys.insert({run.env, run.method, run.seed});
  }
  return SetupLine(report.setup, In(keys));
}

std::string AerCsv(const std::vector<AerRow>& rows) {
  ReportTable table({"env", "method", "set", "mean", "std", "num_seeds"});
  for (const AerRow& r : rows) {
    table.AddRow(
        {r.env, r.method, r.set, CsvNumber(r.mean), CsvNumber(r.std), absl::StrCat(r.num_seeds)});
  }
  return table.Csv();
}

// Table 2: one table per set and "all", envs by methods, the best (within 99%) in bold, and the
// normalised mean over envs.
std::string AerMarkdown(const Report& report) {
  std::map<std::tuple<std::string, std::string, std::string>, const AerRow*> cells;
  for (const AerRow& row : report.aer) cells[{row.env, row.method, row.set}] = &row;
  std::string md =
      "# AER (paper Table 2)\n\n" + SetupLine(report.setup, AnyRun) +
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
    ReportTable table(header);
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
      table.AddRow(row);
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
    table.AddRow(row);
    md += table.Markdown();
  }
  return md;
}

std::string IqmCsv(const std::vector<IqmRow>& rows) {
  ReportTable table({"set", "method", "iqm", "iqm_lower", "iqm_upper", "median", "mean",
                     "optimality_gap", "num_runs", "num_envs"});
  for (const IqmRow& r : rows) {
    table.AddRow({r.set, r.method, CsvNumber(r.iqm.point), CsvNumber(r.iqm.lower),
                  CsvNumber(r.iqm.upper), CsvNumber(r.median), CsvNumber(r.mean),
                  CsvNumber(r.optimality_gap), absl::StrCat(r.num_runs), absl::StrCat(r.num_envs)});
  }
  return table.Csv();
}

std::string IqmMarkdown(const Report& report) {
  ReportTable table(
      {"Set", "Method", "IQM", "95% CI", "Median", "Mean", "Optimality gap", "Runs × envs"});
  for (const IqmRow& r : report.iqm) {
    table.AddRow({r.set, r.method, absl::StrFormat("%.3f", r.iqm.point),
                  absl::StrFormat("[%.3f, %.3f]", r.iqm.lower, r.iqm.upper),
                  absl::StrFormat("%.3f", r.median), absl::StrFormat("%.3f", r.mean),
                  absl::StrFormat("%.3f", r.optimality_gap),
                  absl::StrCat(r.num_runs, " × ", r.num_envs)});
  }
  return "# IQM of normalised scores (paper Fig. 2)\n\n" + IqmSetupLine(report) +
         "\n\n95% stratified-bootstrap percentile CIs.\n\n" + table.Markdown();
}

std::string RunsCsv(const std::vector<UsedRun>& runs) {
  ReportTable table({"env", "method", "seed", "score_train", "score_eval_in", "score_eval_out",
                     "table2_and_curves", "iqm_and_poi", "representation"});
  for (const UsedRun& r : runs) {
    table.AddRow({r.env, r.method, absl::StrCat(r.seed), CsvNumber(r.score_train),
                  CsvNumber(r.score_eval_in), CsvNumber(r.score_eval_out), "1",
                  r.in_iqm_poi ? "1" : "0", r.in_representation ? "1" : "0"});
  }
  return table.Csv();
}

std::string PoiCsv(const std::vector<PoiRow>& rows) {
  ReportTable table({"set", "method_x", "method_y", "poi", "poi_lower", "poi_upper"});
  for (const PoiRow& r : rows) {
    table.AddRow({r.set, r.method_x, r.method_y, CsvNumber(r.poi.point), CsvNumber(r.poi.lower),
                  CsvNumber(r.poi.upper)});
  }
  return table.Csv();
}

// One table per set: P(row > column), "–" on the diagonal and for pairs without an interval.
std::string PoiMarkdown(const Report& report) {
  std::map<std::tuple<std::string, std::string, std::string>, const PoiRow*> cells;
  for (const PoiRow& r : report.poi) cells[{r.set, r.method_x, r.method_y}] = &r;
  std::string md = "# Probability of improvement P(row > column)\n\n" + IqmSetupLine(report) +
                   "\n\nMann-Whitney U / (n m) per env, averaged "
                   "over envs; 95% stratified independent bootstrap CIs.\n";
  for (results::ContextSet set : PaperContextSets()) {
    const std::string name = ContextSetName(set);
    absl::StrAppend(&md, "\n## ", name, "\n\n");
    std::vector<std::string> header = {"X \\ Y"};
    header.insert(header.end(), report.methods.begin(), report.methods.end());
    ReportTable table(header);
    for (const std::string& x : report.methods) {
      std::vector<std::string> row = {x};
      for (const std::string& y : report.methods) {
        auto it = cells.find({name, x, y});
        row.push_back(it == cells.end()
                          ? "–"
                          : absl::StrFormat("%.2f [%.2f, %.2f]", it->second->poi.point,
                                            it->second->poi.lower, it->second->poi.upper));
      }
      table.AddRow(row);
    }
    md += table.Markdown();
  }
  return md;
}

std::string LearningCurvesCsv(const std::vector<CurveRow>& rows) {
  ReportTable table({"env", "method", "set", "step", "mean", "std", "num_seeds"});
  for (const CurveRow& r : rows) {
    table.AddRow({r.env, r.method, r.set, absl::StrCat(r.step), CsvNumber(r.mean), CsvNumber(r.std),
                  absl::StrCat(r.num_seeds)});
  }
  return table.Csv();
}

std::string RepresentationCsv(const std::vector<ProbeRow>& rows) {
  ReportTable table({"env", "method", "r2_mean", "r2_std", "num_runs", "r2_per_context"});
  for (const ProbeRow& r : rows) {
    std::vector<std::string> per_context;
    for (size_t d = 0; d < r.context_names.size(); ++d) {
      per_context.push_back(absl::StrCat(r.context_names[d], "=", CsvNumber(r.r2_per_context[d])));
    }
    table.AddRow({r.env, r.method, CsvNumber(r.r2_mean), CsvNumber(r.r2_std),
                  absl::StrCat(r.num_runs), absl::StrJoin(per_context, ";")});
  }
  return table.Csv();
}

std::string RepresentationMarkdown(const Report& report) {
  RunKeys keys;
  for (const UsedRun& run : report.runs) {
    if (run.in_representation) keys.insert({run.env, run.method, run.seed});
  }
  ReportTable table({"Env", "Method", "R² (mean ± std)", "Runs", "R² per context dimension"});
  for (const ProbeRow& r : report.probes) {
    std::vector<std::string> per_context;
    for (size_t d = 0; d < r.context_names.size(); ++d) {
      per_context.push_back(absl::StrFormat("%s %.3f", r.context_names[d], r.r2_per_context[d]));
    }
    table.AddRow({r.env, r.method, absl::StrFormat("%.3f ± %.3f", r.r2_mean, r.r2_std),
                  absl::StrCat(r.num_runs), absl::StrJoin(per_context, ", ")});
  }
  return "# Linear-probe R² from z to the true context (paper §5.5)\n\n" +
         (keys.empty() ? std::string("No run carries z samples.")
                       : SetupLine(report.setup, In(keys))) +
         "\n\n" + table.Markdown();
}

std::string TsneCsv(const std::vector<TsnePoint>& points) {
  ReportTable table({"env", "method", "seed", "x", "y", "context_index"});
  for (const TsnePoint& p : points) {
    table.AddRow({p.env, p.method, absl::StrCat(p.seed), CsvNumber(p.x), CsvNumber(p.y),
                  absl::StrCat(p.context_index)});
  }
  return table.Csv();
}

// warnings, then evidence_warnings
std::vector<std::string> AllWarnings(const Report& report) {
  std::vector<std::string> all = report.warnings;
  all.insert(all.end(), report.evidence_warnings.begin(), report.evidence_warnings.end());
  return all;
}

std::string WarningsText(const std::vector<std::string>& warnings) {
  std::string text;
  for (const std::string& w : warnings) absl::StrAppend(&text, w, "\n");
  return text;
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
  CTXRL_RETURN_IF_ERROR(ValidateInputs(runs, options));
  CTXRL_ASSIGN_OR_RETURN(const RunGrid grid, ScoreRuns(runs));
  Report report;
  report.envs = grid.envs;
  report.methods = grid.methods;
  report.setup = DescribeSetup(runs, report.envs, report.methods);
  report.evidence_warnings = report.setup.warnings;
  report.aer = AerTable(grid);
  report.curves = LearningCurves(grid);
  report.heatmap = Heatmap(grid);
  AddDiagnostics(grid, report);
  const IqmScores scores = NormalisedScores(grid, report.warnings);
  for (std::string& warning : FewSeedsWarnings(report.methods, scores)) {
    report.evidence_warnings.push_back(std::move(warning));
  }
  report.iqm = IqmTable(report.methods, scores, options);
  report.profiles = ProfilesFigure(report.methods, scores, options);
  report.poi = PoiTable(report.methods, scores, options);
  CTXRL_RETURN_IF_ERROR(AddRepresentation(grid, options, report));
  report.runs = UsedRuns(grid, scores);
  return report;
}

absl::Status WriteReport(const Report& report, const std::string& out_dir) {
  return WriteReport(report, out_dir, ReportSources{});
}

absl::Status WriteReport(const Report& report, const std::string& out_dir,
                         const ReportSources& sources) {
  auto write = [&](absl::string_view name, const std::string& contents) {
    return WriteFileAtomically(absl::StrCat(out_dir, "/", name), contents);
  };
  CTXRL_RETURN_IF_ERROR(write("aer.csv", AerCsv(report.aer)));
  CTXRL_RETURN_IF_ERROR(write("aer.md", AerMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("iqm.csv", IqmCsv(report.iqm)));
  CTXRL_RETURN_IF_ERROR(write("iqm.md", IqmMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("runs.csv", RunsCsv(report.runs)));
  CTXRL_RETURN_IF_ERROR(write("poi.csv", PoiCsv(report.poi)));
  CTXRL_RETURN_IF_ERROR(write("poi.md", PoiMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("learning_curves.csv", LearningCurvesCsv(report.curves)));
  CTXRL_RETURN_IF_ERROR(write("representation.csv", RepresentationCsv(report.probes)));
  CTXRL_RETURN_IF_ERROR(write("representation.md", RepresentationMarkdown(report)));
  CTXRL_RETURN_IF_ERROR(write("tsne.csv", TsneCsv(report.tsne)));
  CTXRL_RETURN_IF_ERROR(write("heatmap.csv", HeatmapCsv(report.heatmap)));
  CTXRL_RETURN_IF_ERROR(write("profiles.csv", ProfilesCsv(report.profiles)));
  CTXRL_RETURN_IF_ERROR(write("diagnostics.csv", DiagnosticsCsv(report.diagnostics)));
  const std::vector<std::string> warnings = AllWarnings(report);
  CTXRL_RETURN_IF_ERROR(write("warnings.txt", WarningsText(warnings)));
  return write("index.md", IndexMarkdown(IndexFor(report, sources, warnings)));
}

}  // namespace ctxrl::eval
