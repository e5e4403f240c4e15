// File: eval/reproduction/ledger.h
//
// The reproduction ledger (eval/reproduction/README.md): the finished runs of the paper's grid,
// committed beside the code, one RunResult file per run under ledger/<env>/, each compacted to
// what the report needs and carrying its results.Provenance (commit, build, CPU, command,
// wall and CPU seconds).
//
//   CTXRL_ASSIGN_OR_RETURN(Segments segments, ParseSegments(text));
//   CTXRL_ASSIGN_OR_RETURN(results::RunResult entry, MakeLedgerEntry(run, segments));
//   CTXRL_ASSIGN_OR_RETURN(std::string path, WriteLedgerEntry(entry, "eval/reproduction/ledger"));
#ifndef CTXRL_EVAL_REPRODUCTION_LEDGER_H_
#define CTXRL_EVAL_REPRODUCTION_LEDGER_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "eval/reproduction/ledger.pb.h"
#include "results/results.pb.h"

namespace ctxrl::eval::reproduction {

// A cell's provenance.txtpb (run_cell.sh's segments). InvalidArgument naming the line on
// malformed text.
absl::StatusOr<Segments> ParseSegments(absl::string_view text);

// The run's provenance: the commit, build, variant and command of its first segment, the
// CPUs of all (distinct, comma-separated), their wall and CPU seconds summed, the first start
// and the last end. InvalidArgument if there is no segment, if the segments name different
// commits or variants (the run would not be one binary's), or if the last one did not exit 0.
absl::StatusOr<results::Provenance> ProvenanceFromSegments(const Segments& segments);

// `run` as the ledger keeps it: each context's episode returns replaced by their mean and
// count (results/scoring.h scores both alike), and of the representation samples only the
// last of each context set (the one the report's probe reads).
results::RunResult Compact(const results::RunResult& run);

// Compact(run) with its provenance. InvalidArgument if the run is not complete.
absl::StatusOr<results::RunResult> MakeLedgerEntry(const results::RunResult& run,
                                                   const Segments& segments);

// Where an entry lives: <ledger_dir>/<env>/<results::RunResultFileName(entry)>.
std::string LedgerPath(const std::string& ledger_dir, const results::RunResult& entry);

// Writes `entry` to LedgerPath atomically, making the env's directory. Returns the path.
absl::StatusOr<std::string> WriteLedgerEntry(const results::RunResult& entry,
                                             const std::string& ledger_dir);

// Every run of a ledger, and every file that is not one (results::ResultsDir's reasons, with
// their paths). NotFound if `ledger_dir` cannot be listed.
struct Ledger {
  std::vector<results::RunResult> runs;  // sorted by (env, method, seed)
  std::vector<std::string> skipped;      // "<path>: <reason>"
};
absl::StatusOr<Ledger> ReadLedger(const std::string& ledger_dir);

// The method of a run's cell and its variant: "DMA*-SH [mask0.4]" -> {"DMA*-SH", "mask0.4"};
// a method without brackets is the default variant, "default".
struct CellMethod {
  std::string method;
  std::string variant;
};
CellMethod SplitMethodLabel(absl::string_view label);

}  // namespace ctxrl::eval::reproduction

#endif  // CTXRL_EVAL_REPRODUCTION_LEDGER_H_
