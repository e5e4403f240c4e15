// aggregate: the paper's tables and figures from a results directory.
//
//   bazel run //eval:aggregate -- --results=DIR[,DIR...] --out=DIR [--bootstrap_reps=5000]
//       [--seed=0] [--tsne_max_points=3000] [--plots=true] [--python=/usr/bin/python3]
//
// Reads every complete run in the --results directories (results/results_io.h; files that are
// corrupt, partial or duplicated are listed on stderr and in OUT/skipped.txt, never counted; a
// run two directories hold alike is counted once, eval/results_dirs.h), writes the tables of
// eval/report.h and OUT/index.md into --out, then draws the figures with eval/plot_results.py
// (matplotlib), which lists them in index.md. Relative paths are taken from the directory
// `bazel run` was started in. Exit codes as base/command_line.h: 0 done; 2 bad input, one
// error line and nothing written (--results or --out missing, --bootstrap_reps <= 0, a results
// directory that cannot be listed or is given twice, two directories holding different runs of
// one env, method and seed, a --sweep that cannot be read or parsed, no complete run to report
// on); 1 failed (a table that cannot be written; the figure script failing, with the tables
// already in --out).
//
// The figures are drawn by eval/figures.h with --python.

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "eval/figures.h"
#include "eval/report.h"
#include "eval/results_dirs.h"
#include "eval/sweep.h"
#include "results/results_io.h"

ABSL_FLAG(std::string, results, "",
          "results directory to read, or several, comma-separated (required); a run in two of "
          "them must be the same run");
ABSL_FLAG(std::string, out, "",
          "directory for the tables and figures; created if missing (required)");
ABSL_FLAG(int, bootstrap_reps, 5000, "bootstrap replicates for the IQM and POI intervals, > 0");
ABSL_FLAG(uint64_t, seed, 0, "seed of the bootstrap and t-SNE random numbers");
ABSL_FLAG(int, tsne_max_points, 3000,
          "z samples per t-SNE embedding, evenly strided (0: no t-SNE)");
ABSL_FLAG(bool, plots, true, "draw the figures (needs python3-matplotlib)");
ABSL_FLAG(std::string, python, "/usr/bin/python3", "interpreter for eval/plot_results.py");
ABSL_FLAG(std::string, sweep, "",
          "the sweep the results belong to (eval/sweep.proto text): its runs missing from "
          "--results are listed on stderr and in OUT/missing.txt (a partial sweep reports what "
          "it has)");

namespace ctxrl::eval {
namespace {

absl::Status Aggregate(const char* argv0) {
  std::vector<std::string> results_dirs;
  for (absl::string_view dir :
       absl::StrSplit(absl::GetFlag(FLAGS_results), ',', absl::SkipEmpty())) {
    results_dirs.push_back(CommandLinePath(std::string(dir)));
  }
  const std::string out = CommandLinePath(absl::GetFlag(FLAGS_out));
  if (results_dirs.empty() || out.empty()) {
    return absl::InvalidArgumentError("--results and --out are required");
  }
  if (absl::GetFlag(FLAGS_bootstrap_reps) <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--bootstrap_reps must be > 0, got ", absl::GetFlag(FLAGS_bootstrap_reps)));
  }
  CTXRL_ASSIGN_OR_RETURN(ResultsDirs dirs, ReadResultsDirs(results_dirs));
  std::cerr << "read " << dirs.runs.size() << " complete runs from "
            << absl::StrJoin(results_dirs, ", ") << "; " << dirs.num_skipped << " files skipped";
  if (dirs.num_identical > 0) {
    std::cerr << ", " << dirs.num_identical << " runs held alike by two directories counted once";
  }
  std::cerr << "\n" << dirs.skipped_report;

  std::string missing;
  if (!absl::GetFlag(FLAGS_sweep).empty()) {
    const std::string sweep_path = CommandLinePath(absl::GetFlag(FLAGS_sweep));
    CTXRL_ASSIGN_OR_RETURN(const std::string text, ReadFile(sweep_path));
    absl::StatusOr<Sweep> sweep = ParseSweep(text);
    if (!sweep.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(sweep_path, ": ", sweep.status().message()));
    }
    CTXRL_ASSIGN_OR_RETURN(const std::vector<PlannedRun> planned, PlanSweep(*sweep));
    missing = MissingRunsReport(MissingRuns(planned, dirs.runs), planned.size());
    std::cerr << missing;
  }

  ReportOptions options;
  options.bootstrap.reps = absl::GetFlag(FLAGS_bootstrap_reps);
  options.bootstrap.seed = absl::GetFlag(FLAGS_seed);
  options.tsne_seed = absl::GetFlag(FLAGS_seed);
  options.tsne_max_points = absl::GetFlag(FLAGS_tsne_max_points);
  CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(dirs.runs, options));
  for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";
  for (const std::string& warning : report.evidence_warnings) {
    std::cerr << "warning: " << warning << "\n";
  }

  ReportSources sources;
  sources.results_dirs = results_dirs;
  sources.num_skipped = dirs.num_skipped + dirs.num_identical;
  if (!missing.empty()) {
    sources.extra_files.push_back({"missing.txt", "the sweep's runs missing from the results"});
  }
  CTXRL_RETURN_IF_ERROR(MakeDirectories(out));
  CTXRL_RETURN_IF_ERROR(
      WriteFileAtomically(absl::StrCat(out, "/skipped.txt"), dirs.skipped_report));
  if (!missing.empty()) {
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(out, "/missing.txt"), missing));
  }
  CTXRL_RETURN_IF_ERROR(WriteReport(report, out, sources));
  std::cerr << "wrote tables and index.md to " << out << "\n";
  if (absl::GetFlag(FLAGS_plots)) {
    CTXRL_RETURN_IF_ERROR(DrawFigures(argv0, out, absl::GetFlag(FLAGS_python)));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "aggregate",
                        "writes the paper's tables and figures for the complete runs of one or "
                        "more results directories; usage: aggregate --results=DIR[,DIR...] "
                        "--out=DIR "
                        "[--sweep=FILE] [--plots=false]",
                        [argv] { return ctxrl::eval::Aggregate(argv[0]); });
}
