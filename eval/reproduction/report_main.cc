// report: the reproduction's report from the committed ledger.
//
//   bazel run //eval/reproduction:report [-- --check] [--allow_mixed_configs]
//
// Reads eval/reproduction/ledger/ (ledger.h), the paper's Table 2 (paper_table2.txtpb), the
// grid (grid.txtpb) and the oracle's ceiling (oracle.txtpb, when present) of the workspace
// `bazel run` was started in (or --workspace), and writes docs/results.md and
// eval/reproduction/tables/{table2,runs,learning_curves}.csv. With --check it writes nothing
// and fails (exit 1) when the committed files differ from what it would write: the test
// //eval/reproduction:report_test runs that. Exit codes as base/command_line.h.
#include <cstdlib>
#include <iostream>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "eval/oracle/oracle_scores.h"
#include "eval/reproduction/ledger.h"
#include "eval/reproduction/reproduction_report.h"
#include "results/scoring.h"

ABSL_FLAG(std::string, workspace, "",
          "the source tree to read and write (default: the one `bazel run` started in)");
ABSL_FLAG(bool, check, false,
          "write nothing; fail if the committed report differs from the ledger's");
ABSL_FLAG(bool, allow_mixed_configs, false,
          "report a cell whose runs ran different configurations, with a warning");
ABSL_FLAG(int, bootstrap_reps, 5000, "bootstrap resamples of every CI (> 0)");

namespace ctxrl::eval::reproduction {
namespace {

constexpr char kCommand[] = "bazel run //eval/reproduction:report";

absl::StatusOr<std::string> Workspace() {
  if (!absl::GetFlag(FLAGS_workspace).empty()) return absl::GetFlag(FLAGS_workspace);
  const char* workspace = std::getenv("BUILD_WORKSPACE_DIRECTORY");
  if (workspace == nullptr) {
    return absl::InvalidArgumentError("no --workspace, and not started by `bazel run`");
  }
  return std::string(workspace);
}

template <typename Message>
absl::StatusOr<Message> ReadTextProto(const std::string& path, absl::string_view what) {
  CTXRL_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  Message message;
  absl::Status parsed = ParseTextProto(text, what, &message);
  if (!parsed.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", parsed.message()));
  return message;
}

absl::StatusOr<std::vector<OracleAer>> ReadOracle(const std::string& path) {
  struct stat info;
  if (stat(path.c_str(), &info) != 0) return std::vector<OracleAer>{};
  CTXRL_ASSIGN_OR_RETURN(oracle::OracleScores scores, oracle::ReadOracleScores(path));
  std::vector<OracleAer> rows;
  for (const oracle::OracleRow& row : scores.rows()) {
    rows.push_back({row.env(), results::ContextSetName(row.set()), row.aer(), row.controller()});
  }
  return rows;
}

absl::Status Run() {
  CTXRL_ASSIGN_OR_RETURN(const std::string root, Workspace());
  ReproductionInputs inputs;
  inputs.command = kCommand;
  inputs.ledger_path = "eval/reproduction/ledger/";
  CTXRL_ASSIGN_OR_RETURN(Ledger ledger, ReadLedger(root + "/eval/reproduction/ledger"));
  inputs.runs = std::move(ledger.runs);
  for (std::string& skipped : ledger.skipped) {
    // paths relative to the workspace, so that the report reads the same from any clone
    if (skipped.rfind(root + "/", 0) == 0) skipped = skipped.substr(root.size() + 1);
    inputs.skipped.push_back(absl::StrCat("not a run: ", skipped));
  }
  CTXRL_ASSIGN_OR_RETURN(inputs.paper, ReadTextProto<PaperTable>(
                                           root + "/eval/reproduction/paper_table2.txtpb",
                                           "PaperTable"));
  CTXRL_ASSIGN_OR_RETURN(inputs.grid,
                         ReadTextProto<Grid>(root + "/eval/reproduction/grid.txtpb", "Grid"));
  CTXRL_ASSIGN_OR_RETURN(inputs.oracle, ReadOracle(root + "/eval/reproduction/oracle.txtpb"));
  ReproductionOptions options;
  options.allow_mixed_configs = absl::GetFlag(FLAGS_allow_mixed_configs);
  if (absl::GetFlag(FLAGS_bootstrap_reps) <= 0) {
    return absl::InvalidArgumentError("--bootstrap_reps must be > 0");
  }
  options.bootstrap.reps = absl::GetFlag(FLAGS_bootstrap_reps);
  CTXRL_ASSIGN_OR_RETURN(ReproductionFiles files, BuildReproductionReport(inputs, options));

  const std::vector<std::pair<std::string, const std::string*>> outputs = {
      {"docs/results.md", &files.markdown},
      {"eval/reproduction/tables/table2.csv", &files.table2_csv},
      {"eval/reproduction/tables/runs.csv", &files.runs_csv},
      {"eval/reproduction/tables/learning_curves.csv", &files.curves_csv},
  };
  if (absl::GetFlag(FLAGS_check)) {
    std::vector<std::string> stale;
    for (const auto& [path, contents] : outputs) {
      absl::StatusOr<std::string> committed = ReadFile(absl::StrCat(root, "/", path));
      if (!committed.ok() || *committed != *contents) stale.push_back(path);
    }
    if (!stale.empty()) {
      return absl::DataLossError(absl::StrCat(
          "the committed report differs from the ledger's: ", absl::StrJoin(stale, ", "),
          "; run `", kCommand, "` and commit what it writes"));
    }
    std::cout << "the committed report is the ledger's (" << inputs.runs.size() << " runs)\n";
    return absl::OkStatus();
  }
  CTXRL_RETURN_IF_ERROR(MakeDirectories(root + "/eval/reproduction/tables"));
  for (const auto& [path, contents] : outputs) {
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(root, "/", path), *contents));
    std::cout << "wrote " << path << "\n";
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval::reproduction

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "report",
                        "writes docs/results.md (the paper's Table 2 beside this build's) from "
                        "the reproduction ledger; usage: report [--check] [--allow_mixed_configs]",
                        ctxrl::eval::reproduction::Run);
}
