#include "eval/report.h"

#include <algorithm>
#include <cstdint>
#include <initializer_list>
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
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "eval/report_config.h"
#include "eval/report_diagnostics.h"
#include "eval/report_grid.h"
#include "eval/report_heatmap.h"
#include "eval/report_profiles.h"
#include "eval/report_rows.h"
#include "eval/representation.h"
#include "eval/statistics.h"
#include "results/results.pb.h"
#include "results/scoring.h"

namespace ctxrl::eval {
namespace {

using results::ContextSetName;
using results::PaperContextSets;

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
      const auto [mean, std] = MeanAndStd(scores);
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
        const auto [mean, std] = MeanAndStd(aers);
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

// The envs on which every method has runs; appends to `warnings` each env left out.
std::vector<std::string> IqmTasks(const RunGrid& grid, std::vector<std::string>& warnings) {
  std::vector<std::string> tasks;
  for (const std::string& env : grid.envs) {
    std::vector<std::string> missing;
    for (const std::string& method : grid.methods) {
      if (grid.Find(env, method) == nullptr) missing.push_back(method);
    }
    if (missing.empty()) {
      tasks.push_back(env);
    } else {
      warnings.push_back(absl::StrCat("env ", env, " left out of IQM and POI: no runs of ",
                                      absl::StrJoin(missing, ", ")));
    }
  }
  return tasks;
}

// Appends to `warnings` each env left out (IqmTasks) and each method whose seeds were cut.
IqmScores NormalisedScores(const RunGrid& grid, std::vector<std::string>& warnings) {
  IqmScores scores;
  scores.tasks = IqmTasks(grid, warnings);
  if (scores.tasks.empty()) return scores;
  for (const std::string& method : grid.methods) {
    size_t rows = SIZE_MAX;
    for (const std::string& env : scores.tasks) {
      rows = std::min(rows, grid.Find(env, method)->size());
    }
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
    std::tie(row.r2_mean, row.r2_std) = MeanAndStd(r2);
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

}  // namespace ctxrl::eval
