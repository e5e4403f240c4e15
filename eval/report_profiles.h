// File: eval/report_profiles.h
//
// Performance profiles (rliable's score distributions, Agarwal et al. 2021, Fig. 3): for each
// threshold tau in [0, 1], the fraction of a method's runs whose normalised score exceeds tau,
// averaged over tasks (rliable's run-score distribution: per task the fraction of runs with
// score > tau, then the mean over tasks), with a pointwise percentile band from the same
// stratified bootstrap as the IQM's intervals (eval/statistics.h). The curve starts at 1 when
// every score is above 0 and never rises.
//
//   std::vector<ProfileRow> rows =
//       PerformanceProfile("train", "DR", scores, ProfileThresholds(101), BootstrapOptions{});
#ifndef CTXRL_EVAL_REPORT_PROFILES_H_
#define CTXRL_EVAL_REPORT_PROFILES_H_

#include <string>
#include <vector>

#include "eval/statistics.h"

namespace ctxrl::eval {

// One point of one method's profile on one set.
struct ProfileRow {
  std::string set, method;
  double tau = 0.0;
  // The fraction of runs with normalised score > tau (mean over tasks), in [0, 1], and its
  // 95% (BootstrapOptions::confidence) percentile-bootstrap band.
  double fraction = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  int num_runs = 0;  // rows of the score matrix (seeds)
  int num_envs = 0;  // columns (tasks)
};

// `count` thresholds evenly spaced over [0, 1] (numpy's linspace). REQUIRES: count >= 2.
std::vector<double> ProfileThresholds(int count);

// For each threshold, the mean over the columns of `scores` [runs, tasks] of the fraction of
// the column's entries > tau. REQUIRES: scores.size() > 0.
std::vector<double> FractionsAbove(const ScoreMatrix& scores, const std::vector<double>& taus);

// The profile of one method on one set over `taus`, the band drawn from `bootstrap.reps`
// stratified resamples of `scores` (REQUIRES: as StratifiedBootstrapCi).
std::vector<ProfileRow> PerformanceProfile(const std::string& set, const std::string& method,
                                           const ScoreMatrix& scores,
                                           const std::vector<double>& taus,
                                           const BootstrapOptions& bootstrap);

// profiles.csv: set,method,tau,fraction,lower,upper,num_runs,num_envs.
std::string ProfilesCsv(const std::vector<ProfileRow>& rows);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_REPORT_PROFILES_H_
