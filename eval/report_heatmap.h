// File: eval/report_heatmap.h
//
// Per-context returns (a CARL-style heatmap): for each env x method, the mean episode return of
// every context instance of every set at the run's last evaluation, averaged over seeds, with
// the context's named parameters (Table 1's two per env), so that a figure can place each context
// on its parameters and show where in the context space a method fails.
//
//   std::vector<HeatmapRow> rows = ContextHeatmap({&run0, &run1});
//   WriteFileAtomically(out + "/heatmap.csv", HeatmapCsv(rows));
#ifndef CTXRL_EVAL_REPORT_HEATMAP_H_
#define CTXRL_EVAL_REPORT_HEATMAP_H_

#include <cstdint>
#include <string>
#include <vector>

#include "results/results.pb.h"

namespace ctxrl::eval {

// One context instance of one set, for one env x method.
struct HeatmapRow {
  std::string env, method, set;  // set: ContextSetName
  int context_index = 0;
  // The context's parameters as its ContextReturns names them ("mass", "actuator_factor"), in
  // their order, and their values in the env's units.
  std::vector<std::string> names;
  std::vector<double> values;
  // The step of the last evaluation of the set (the latest over the seeds, which differ only
  // when their budgets do).
  int64_t step = 0;
  // Mean and population std (ddof = 0) over seeds of the context's mean episode return
  // (results::ContextMeanReturn, compacted results included) at each seed's last evaluation.
  double mean_return = 0.0;
  double std_return = 0.0;
  int num_seeds = 0;
};

// The rows of the runs of one env x method (REQUIRES: non-empty, one env and method; every
// context of every set has returns or is compacted, as BuildReport checks), in the paper's set
// order, then context_index. A context is the same across seeds when its set, index and
// parameters are.
std::vector<HeatmapRow> ContextHeatmap(const std::vector<const results::RunResult*>& runs);

// heatmap.csv: env,method,set,context_index,context,param_x,x,param_y,y,step,mean_return,
// std_return,num_seeds. `context` holds every parameter ("mass=0.5;actuator_factor=1"); x and y
// are the first two (empty when a context has fewer).
std::string HeatmapCsv(const std::vector<HeatmapRow>& rows);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_HEATMAP_H_
