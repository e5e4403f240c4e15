// File: eval/statistics.h
//
// Zero-shot statistics of the paper's §5.1, computed as the reference does
// (docs/protocol.md):
//
//   * min-max normalisation with per-environment return bounds (the AER of a set and a
//     run's score are results/scoring.h);
//   * aggregate metrics over a score matrix [runs, tasks]: IQM (scipy's
//     trim_mean(x, 0.25) over all entries), median and mean of the per-task means,
//     and the optimality gap (rliable's definitions);
//   * stratified bootstrap percentile confidence intervals (rliable's
//     StratifiedBootstrap: runs are resampled with replacement within each task);
//   * probability of improvement P(X > Y) by the Mann-Whitney U statistic, per task,
//     averaged over tasks, with stratified independent bootstrap CIs.
//
// A "task" is one environment (a column); a "run" is one seed (a row). All bootstrap
// randomness comes from ctxrl::Rng, so a (seed, input) pair gives the same interval on
// every machine.
//
//   ScoreMatrix scores(10, 6);  // 10 seeds x 6 envs, normalised scores
//   double iqm = Iqm(scores);
//   IntervalEstimate ci = StratifiedBootstrapCi(scores, Iqm, BootstrapOptions{});
#ifndef CTXRL_EVAL_STATISTICS_H_
#define CTXRL_EVAL_STATISTICS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace ctxrl::eval {

// Scores of one method: rows are runs (seeds), columns are tasks (environments).
// [num_runs, num_tasks]
using ScoreMatrix = Eigen::MatrixXd;

// ---- normalisation ------------------------------------------------------------------
// (Per-run quantities, the AER and the run score, are results/scoring.h.)

// Return bounds used for min-max normalisation (paper §5.3).
struct NormalizationBounds {
  double lower = 0.0;
  double upper = 1.0;
};

// The bounds of a known environment: di 0-100, di_friction 0-100, ode 0-200,
// cartpole / ball_in_cup / walker 0-1000, reacher_easy / reacher_hard / cheetah_run 0-1000,
// walker2d 0-4592.3 and hopper 0-3234.3 (docs/decisions.md).
// NotFound for any other name; the message names the known environments.
absl::StatusOr<NormalizationBounds> BoundsForEnv(absl::string_view env);

// The environments BoundsForEnv knows, in the paper's table order, then the reachers, the
// cheetah, walker2d and hopper.
std::vector<std::string> KnownEnvs();

// (score - lower) / (upper - lower). Not clipped: a return above the bound stays > 1.
// REQUIRES: bounds.upper > bounds.lower.
double Normalize(double score, const NormalizationBounds& bounds);

// ---- aggregate metrics over a score matrix ------------------------------------------

// scipy.stats.trim_mean(values, proportion): sorts the n values, drops
// floor(proportion * n) from each end and averages the rest.
// REQUIRES: non-empty; 0 <= proportion < 0.5.
double TrimMean(absl::Span<const double> values, double proportion);

// Interquartile mean: TrimMean over all runs x tasks entries with proportion 0.25
// (rliable's aggregate_iqm). REQUIRES: scores.size() > 0.
double Iqm(const ScoreMatrix& scores);

// Median over tasks of the per-task mean over runs (rliable's aggregate_median).
// REQUIRES: scores.size() > 0.
double Median(const ScoreMatrix& scores);

// Mean over tasks of the per-task mean over runs (rliable's aggregate_mean).
// REQUIRES: scores.size() > 0.
double Mean(const ScoreMatrix& scores);

// gamma minus the mean of min(score, gamma) over all entries (rliable's
// aggregate_optimality_gap; the paper's normalised scores use gamma = 1).
// REQUIRES: scores.size() > 0.
double OptimalityGap(const ScoreMatrix& scores, double gamma = 1.0);

// numpy's mean and std with ddof = 0, as {mean, std}: how the reference states a score's
// spread over seeds. REQUIRES: non-empty.
std::pair<double, double> MeanAndStd(absl::Span<const double> values);

// Linear-interpolation percentile, as numpy.percentile's default method:
// position p/100 * (n - 1) in the sorted values. REQUIRES: non-empty; 0 <= p <= 100.
double Percentile(std::vector<double> values, double p);

// ---- interval estimates --------------------------------------------------------------

// An aggregate's point estimate on the observed data and its bootstrap interval.
struct IntervalEstimate {
  double point = 0.0;
  double lower = 0.0;
  double upper = 0.0;
};

struct BootstrapOptions {
  // Bootstrap replicates. DMASH uses 5000 (rliable's default is 50000).
  int reps = 5000;
  // Two-sided coverage of the percentile interval, in (0, 1).
  double confidence = 0.95;
  // Seed of the ctxrl::Rng that draws the resamples.
  uint64_t seed = 0;
};

// An aggregate metric of a score matrix (Iqm, Median, Mean, ...).
using AggregateFn = std::function<double(const ScoreMatrix&)>;

// Percentile-bootstrap CI of `aggregate` (rliable's StratifiedBootstrap with
// task_bootstrap = False): every replicate resamples num_runs rows with replacement,
// independently within each task column, and evaluates `aggregate` on it. The bounds
// are the (1 - confidence)/2 and (1 + confidence)/2 percentiles of the replicates.
// REQUIRES: scores.size() > 0; options.reps > 0; 0 < options.confidence < 1.
IntervalEstimate StratifiedBootstrapCi(const ScoreMatrix& scores, const AggregateFn& aggregate,
                                       const BootstrapOptions& options);

// The same replicates as StratifiedBootstrapCi (same seed, same resamples), returned
// instead of summarised: [options.reps].
std::vector<double> StratifiedBootstrapReplicates(const ScoreMatrix& scores,
                                                  const AggregateFn& aggregate,
                                                  const BootstrapOptions& options);

// ---- probability of improvement ------------------------------------------------------

// P(X > Y) for one task: the Mann-Whitney U statistic of x over y divided by
// n_x * n_y, i.e. the fraction of pairs with x > y, ties counting one half.
// REQUIRES: both non-empty.
double PairwiseProbabilityOfImprovement(absl::Span<const double> x, absl::Span<const double> y);

// rliable's probability_of_improvement: the per-task P(X > Y) (columns of `x` against
// the same columns of `y`) averaged over tasks. Runs may differ in number.
// `x`: [n_x, num_tasks], `y`: [n_y, num_tasks].
// REQUIRES: x.cols() == y.cols() > 0; x.rows() > 0; y.rows() > 0.
double ProbabilityOfImprovement(const ScoreMatrix& x, const ScoreMatrix& y);

// POI with a percentile-bootstrap CI (rliable's StratifiedIndependentBootstrap): every
// replicate resamples the runs of x and, independently, those of y, within each task.
// REQUIRES: as ProbabilityOfImprovement and StratifiedBootstrapCi.
IntervalEstimate ProbabilityOfImprovementCi(const ScoreMatrix& x, const ScoreMatrix& y,
                                            const BootstrapOptions& options);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_STATISTICS_H_
