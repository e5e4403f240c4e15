// File: eval/reproduction/reproduction_report.h
//
// The reproduction's report (docs/results.md): the ledger's runs set beside the paper's
// Table 2 — each cell as the mean over seeds with a 95 % bootstrap CI, the paper's value, the
// difference and whether the paper's value lies in the CI —, the oracle's ceiling, per-set
// AER, the IQM per set (Figure 2), the probability that DMA*-SH improves on each other method
// (Figure 4), the learning curves (Figure 8, as CSV), the deviations' cells beside the
// defaults, the run-score rule against the final evaluation alone, the grid's progress, the
// commits and CPUs used and what the grid cost.
//
// A cell is one (env, method label): "DMA*-SH" is the default configuration, "DMA*-SH
// [mask0.4]" a deviation (ledger.h, SplitMethodLabel). A run enters the tables only with its
// provenance; one without is listed as such.
//
//   CTXRL_ASSIGN_OR_RETURN(ReproductionFiles files, BuildReproductionReport(inputs, {}));
#ifndef CTXRL_EVAL_REPRODUCTION_REPRODUCTION_REPORT_H_
#define CTXRL_EVAL_REPRODUCTION_REPRODUCTION_REPORT_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "eval/reproduction/ledger.pb.h"
#include "eval/reproduction/paper.pb.h"
#include "eval/statistics.h"
#include "results/results.pb.h"

namespace ctxrl::eval::reproduction {

// The best reachable AER of one context set by a controller told the context.
struct OracleAer {
  std::string env;
  std::string set;  // results::ContextSetName
  double aer = 0.0;
  std::string controller;
};

struct ReproductionInputs {
  std::vector<results::RunResult> runs;  // the ledger's
  std::vector<std::string> skipped;      // ledger files that are not runs, with the reason
  PaperTable paper;
  Grid grid;
  std::vector<OracleAer> oracle;
  // Named in the report's header: the command that wrote it and the ledger's path.
  std::string command;
  std::string ledger_path;
};

struct ReproductionOptions {
  // A cell whose runs ran different configurations (execution fields aside) is refused
  // unless this is set; then it is reported with a warning.
  bool allow_mixed_configs = false;
  BootstrapOptions bootstrap;
};

struct ReproductionFiles {
  std::string markdown;         // docs/results.md
  std::string table2_csv;       // every cell: env, method, variant, seeds, mean, CI, paper
  std::string runs_csv;         // every run: scores, cost, commit
  std::string curves_csv;       // learning curves of every cell, per set
};

// InvalidArgument if a cell mixes configurations (naming the cell, its runs and the first
// line that differs) and options.allow_mixed_configs is false, or if a run cannot be scored
// (the message names it).
absl::StatusOr<ReproductionFiles> BuildReproductionReport(const ReproductionInputs& inputs,
                                                          const ReproductionOptions& options);

}  // namespace ctxrl::eval::reproduction

#endif  // CTXRL_EVAL_REPRODUCTION_REPRODUCTION_REPORT_H_
