// aggregate: the paper's tables and figures from a results directory.
//
//   bazel run //eval:aggregate -- --results=DIR --out=DIR [--bootstrap_reps=5000] [--seed=0]
//       [--tsne_max_points=3000] [--plots=true] [--python=/usr/bin/python3]
//
// Reads every complete run in --results (results/results_io.h; files that are corrupt,
// partial or duplicated are listed on stderr and in OUT/skipped.txt, never counted),
// writes the tables of eval/report.h into --out, then draws the figures with
// eval/plot_results.py (matplotlib). Relative paths are taken from the directory
// `bazel run` was started in. Exit codes as base/command_line.h: 0 done; 2 bad input, one
// error line and nothing written (--results or --out missing, --bootstrap_reps <= 0, a results
// directory that cannot be listed, a --sweep that cannot be read or parsed, no complete run
// to report on); 1 failed (a table that cannot be written; the figure script failing, with
// the tables already in --out).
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
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "eval/figures.h"
#include "eval/report.h"
#include "eval/sweep.h"
#include "results/results_io.h"

ABSL_FLAG(std::string, results, "", "results directory to read (required)");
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
  const std::string results_dir = CommandLinePath(absl::GetFlag(FLAGS_results));
  const std::string out = CommandLinePath(absl::GetFlag(FLAGS_out));
  if (results_dir.empty() || out.empty()) {
    return absl::InvalidArgumentError("--results and --out are required");
  }
  if (absl::GetFlag(FLAGS_bootstrap_reps) <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--bootstrap_reps must be > 0, got ", absl::GetFlag(FLAGS_bootstrap_reps)));
  }
  CTXRL_ASSIGN_OR_RETURN(results::ResultsDir dir, results::ResultsDir::Open(results_dir));
  std::cerr << "read " << dir.runs().size() << " complete runs from " << results_dir << "; "
            << dir.skipped().size() << " files skipped\n"
            << dir.SkippedReport();

  std::string missing;
  if (!absl::GetFlag(FLAGS_sweep).empty()) {
    const std::string sweep_path = CommandLinePath(absl::GetFlag(FLAGS_sweep));
    CTXRL_ASSIGN_OR_RETURN(const std::string text, ReadFile(sweep_path));
    absl::StatusOr<Sweep> sweep = ParseSweep(text);
    if (!sweep.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(sweep_path, ": ", sweep.status().message()));
    }
    CTXRL_ASSIGN_OR_RETURN(const std::vector<PlannedRun> planned, PlanSweep(*sweep));
    missing = MissingRunsReport(MissingRuns(planned, dir.runs()), planned.size());
    std::cerr << missing;
  }

  ReportOptions options;
  options.bootstrap.reps = absl::GetFlag(FLAGS_bootstrap_reps);
  options.bootstrap.seed = absl::GetFlag(FLAGS_seed);
  options.tsne_seed = absl::GetFlag(FLAGS_seed);
  options.tsne_max_points = absl::GetFlag(FLAGS_tsne_max_points);
  CTXRL_ASSIGN_OR_RETURN(Report report, BuildReport(dir.runs(), options));
  for (const std::string& warning : report.warnings) std::cerr << "warning: " << warning << "\n";

  CTXRL_RETURN_IF_ERROR(MakeDirectories(out));
  CTXRL_RETURN_IF_ERROR(WriteReport(report, out));
  CTXRL_RETURN_IF_ERROR(
      WriteFileAtomically(absl::StrCat(out, "/skipped.txt"), dir.SkippedReport()));
  if (!missing.empty()) {
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(out, "/missing.txt"), missing));
  }
  std::cerr << "wrote tables to " << out << "\n";
  if (absl::GetFlag(FLAGS_plots)) {
    CTXRL_RETURN_IF_ERROR(DrawFigures(argv0, out, absl::GetFlag(FLAGS_python)));
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "aggregate",
                        "writes the paper's tables and figures for the complete runs of a "
                        "results directory; usage: aggregate --results=DIR --out=DIR "
                        "[--sweep=FILE] [--plots=false]",
                        [argv] { return ctxrl::eval::Aggregate(argv[0]); });
}
