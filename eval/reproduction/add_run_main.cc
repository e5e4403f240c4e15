// add_run: takes finished cells of the reproduction grid into the ledger.
//
//   bazel run //eval/reproduction:add_run -- RUN_DIR... [--ledger=DIR] [--replace]
//
// RUN_DIR is a directory eval/reproduction/run_cell.sh made: its out/ holds the one complete
// RunResult, its provenance.txtpb the segments that ran it. Each run is compacted and
// written, with its provenance, to <ledger>/<env>/<file>.runresult.pb (ledger.h). The ledger
// defaults to eval/reproduction/ledger of the workspace `bazel run` was started in. A run
// already in the ledger is left alone unless --replace. Exit codes as base/command_line.h.
#include <cstdlib>
#include <iostream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "eval/reproduction/ledger.h"
#include "results/results_io.h"

ABSL_FLAG(std::string, ledger, "",
          "the ledger directory (default: eval/reproduction/ledger of the workspace)");
ABSL_FLAG(bool, replace, false, "overwrite a run that is already in the ledger");

namespace ctxrl::eval::reproduction {
namespace {

std::string DefaultLedger() {
  const char* workspace = std::getenv("BUILD_WORKSPACE_DIRECTORY");
  return absl::StrCat(workspace == nullptr ? "." : workspace, "/eval/reproduction/ledger");
}

absl::Status AddRun(const std::string& run_dir, const std::string& ledger) {
  CTXRL_ASSIGN_OR_RETURN(results::ResultsDir out,
                         results::ResultsDir::Open(absl::StrCat(run_dir, "/out")));
  if (out.runs().size() != 1) {
    return absl::FailedPreconditionError(absl::StrCat(
        run_dir, "/out holds ", out.runs().size(), " complete runs; expected one (",
        out.SkippedReport().empty() ? "no other file" : out.SkippedReport(), ")"));
  }
  const std::string provenance_path = absl::StrCat(run_dir, "/provenance.txtpb");
  CTXRL_ASSIGN_OR_RETURN(std::string text, ReadFile(provenance_path));
  absl::StatusOr<Segments> segments = ParseSegments(text);
  if (!segments.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(provenance_path, ": ", segments.status().message()));
  }
  absl::StatusOr<results::RunResult> entry = MakeLedgerEntry(out.runs().front(), *segments);
  if (!entry.ok()) {
    return absl::Status(entry.status().code(),
                        absl::StrCat(run_dir, ": ", entry.status().message()));
  }
  const std::string path = LedgerPath(ledger, *entry);
  struct stat info;
  if (stat(path.c_str(), &info) == 0 && !absl::GetFlag(FLAGS_replace)) {
    std::cout << "already in the ledger: " << path << "\n";
    return absl::OkStatus();
  }
  CTXRL_RETURN_IF_ERROR(WriteLedgerEntry(*entry, ledger).status());
  std::cout << "added " << path << " (" << entry->provenance().cpu_seconds() / 60.0
            << " core-minutes)\n";
  return absl::OkStatus();
}

absl::Status Run(const std::vector<std::string>& run_dirs) {
  if (run_dirs.empty()) {
    return absl::InvalidArgumentError("no RUN_DIR given (usage: add_run RUN_DIR...)");
  }
  const std::string ledger =
      absl::GetFlag(FLAGS_ledger).empty() ? DefaultLedger() : absl::GetFlag(FLAGS_ledger);
  for (const std::string& run_dir : run_dirs) CTXRL_RETURN_IF_ERROR(AddRun(run_dir, ledger));
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval::reproduction

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "add_run",
                        "takes finished cells of the reproduction grid into the ledger; usage: "
                        "add_run RUN_DIR... [--ledger=DIR] [--replace]",
                        ctxrl::eval::reproduction::Run);
}
