#include "eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "base/check.h"
#include "base/rng.h"

namespace ctxrl::eval {
namespace {

struct EnvBounds {
  const char* name;
  NormalizationBounds bounds;
};

// paper §5.3; the reference divides by the upper bound (the lower bound is 0 for all)
constexpr EnvBounds kEnvBounds[] = {
    {"di", {0.0, 100.0}},        {"di_friction", {0.0, 100.0}},  {"ode", {0.0, 200.0}},
    {"cartpole", {0.0, 1000.0}}, {"ball_in_cup", {0.0, 1000.0}}, {"walker", {0.0, 1000.0}},
    // the later release's reachers: 1000 steps of a reward in {0, 1}, as the DM Control tasks
    // above
    {"reacher_easy", {0.0, 1000.0}}, {"reacher_hard", {0.0, 1000.0}},
    // and cheetah: 1000 steps of a reward in [0, 1]
    {"cheetah_run", {0.0, 1000.0}},
    // Gymnasium's Walker2d has no bound: D4RL's expert return (docs/decisions.md)
    {"walker2d", {0.0, 4592.3}},
    // nor Hopper: D4RL's expert return for it, by the same rule (docs/decisions.md)
    {"hopper", {0.0, 3234.3}},
};

double MeanOf(absl::Span<const double> values) {
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

// Draws one stratified resample of `scores` into `out` (same shape).
void ResampleWithinTasks(const ScoreMatrix& scores, Rng& rng, ScoreMatrix& out) {
  const Eigen::Index runs = scores.rows();
  for (Eigen::Index task = 0; task < scores.cols(); ++task) {
    for (Eigen::Index run = 0; run < runs; ++run) {
      const auto pick = static_cast<Eigen::Index>(rng.UniformInt(static_cast<uint64_t>(runs)));
      out(run, task) = scores(pick, task);
    }
  }
}

void CheckBootstrapOptions(const BootstrapOptions& options) {
  CTXRL_CHECK_GT(options.reps, 0) << "bootstrap needs at least one replicate";
  CTXRL_CHECK(options.confidence > 0.0 && options.confidence < 1.0)
      << "confidence " << options.confidence << " is not in (0, 1)";
}

IntervalEstimate Summarise(double point, std::vector<double> replicates, double confidence) {
  const double tail = 100.0 * (1.0 - confidence) / 2.0;
  IntervalEstimate estimate;
  estimate.point = point;
  estimate.lower = Percentile(replicates, tail);
  estimate.upper = Percentile(std::move(replicates), 100.0 - tail);
  return estimate;
}

}  // namespace

absl::StatusOr<NormalizationBounds> BoundsForEnv(absl::string_view env) {
  for (const EnvBounds& entry : kEnvBounds) {
    if (env == entry.name) return entry.bounds;
  }
  return absl::NotFoundError(absl::StrCat("no normalisation bounds for environment '", env,
                                          "'; known: ", absl::StrJoin(KnownEnvs(), ", ")));
}

std::vector<std::string> KnownEnvs() {
  std::vector<std::string> names;
  for (const EnvBounds& entry : kEnvBounds) names.emplace_back(entry.name);
  return names;
}

double Normalize(double score, const NormalizationBounds& bounds) {
  CTXRL_CHECK_GT(bounds.upper, bounds.lower) << "empty normalisation range";
  return (score - bounds.lower) / (bounds.upper - bounds.lower);
}

double TrimMean(absl::Span<const double> values, double proportion) {
  CTXRL_CHECK(!values.empty()) << "trimmed mean of no values";
  CTXRL_CHECK(proportion >= 0.0 && proportion < 0.5) << "proportion " << proportion;
  // scipy: lowercut = int(proportion * nobs), uppercut = nobs - lowercut
  const size_t n = values.size();
  const auto cut = static_cast<size_t>(proportion * static_cast<double>(n));
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  return MeanOf(absl::MakeConstSpan(sorted).subspan(cut, n - 2 * cut));
}

std::pair<double, double> MeanAndStd(absl::Span<const double> values) {
  CTXRL_CHECK(!values.empty()) << "mean and std of no values";
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double var = 0.0;
  for (double v : values) var += (v - mean) * (v - mean);
  return {mean, std::sqrt(var / static_cast<double>(values.size()))};
}

double Iqm(const ScoreMatrix& scores) {
  CTXRL_CHECK_GT(scores.size(), 0) << "IQM of an empty score matrix";
  return TrimMean(absl::MakeConstSpan(scores.data(), static_cast<size_t>(scores.size())), 0.25);
}

double Median(const ScoreMatrix& scores) {
  CTXRL_CHECK_GT(scores.size(), 0) << "median of an empty score matrix";
  Eigen::VectorXd task_means = scores.colwise().mean().transpose();
  std::vector<double> means(task_means.data(), task_means.data() + task_means.size());
  return Percentile(std::move(means), 50.0);
}

double Mean(const ScoreMatrix& scores) {
  CTXRL_CHECK_GT(scores.size(), 0) << "mean of an empty score matrix";
  return scores.colwise().mean().mean();
}

double OptimalityGap(const ScoreMatrix& scores, double gamma) {
  CTXRL_CHECK_GT(scores.size(), 0) << "optimality gap of an empty score matrix";
  // a plain loop: Eigen's vectorised min-reduction trips gcc 12's -Wmaybe-uninitialized
  double sum = 0.0;
  for (Eigen::Index i = 0; i < scores.size(); ++i) sum += std::min(scores.data()[i], gamma);
  return gamma - sum / static_cast<double>(scores.size());
}

double Percentile(std::vector<double> values, double p) {
  CTXRL_CHECK(!values.empty()) << "percentile of no values";
  CTXRL_CHECK(p >= 0.0 && p <= 100.0) << "percentile " << p;
  const double position = p / 100.0 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  // two partial selections instead of a full sort
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(below),
                   values.end());
  const double low = values[below];
  if (above == below) return low;
  const double high =
      *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(above), values.end());
  return low + (position - static_cast<double>(below)) * (high - low);
}

std::vector<double> StratifiedBootstrapReplicates(const ScoreMatrix& scores,
                                                  const AggregateFn& aggregate,
                                                  const BootstrapOptions& options) {
  CTXRL_CHECK_GT(scores.size(), 0) << "bootstrap of an empty score matrix";
  CheckBootstrapOptions(options);
  Rng rng(options.seed);
  ScoreMatrix resample(scores.rows(), scores.cols());
  std::vector<double> replicates(static_cast<size_t>(options.reps));
  for (double& replicate : replicates) {
    ResampleWithinTasks(scores, rng, resample);
    replicate = aggregate(resample);
  }
  return replicates;
}

IntervalEstimate StratifiedBootstrapCi(const ScoreMatrix& scores, const AggregateFn& aggregate,
                                       const BootstrapOptions& options) {
  return Summarise(aggregate(scores), StratifiedBootstrapReplicates(scores, aggregate, options),
                   options.confidence);
}

double PairwiseProbabilityOfImprovement(absl::Span<const double> x, absl::Span<const double> y) {
  CTXRL_CHECK(!x.empty() && !y.empty()) << "POI needs runs on both sides";
  // U = #(x > y) + 0.5 #(x == y); counted in half-units to stay exact
  int64_t half_wins = 0;
  for (double xi : x) {
    for (double yj : y) half_wins += xi > yj ? 2 : (xi == yj ? 1 : 0);
  }
  return static_cast<double>(half_wins) / (2.0 * static_cast<double>(x.size() * y.size()));
}

double ProbabilityOfImprovement(const ScoreMatrix& x, const ScoreMatrix& y) {
  CTXRL_CHECK_EQ(x.cols(), y.cols()) << "POI: tasks differ";
  CTXRL_CHECK(x.cols() > 0 && x.rows() > 0 && y.rows() > 0)
      << "POI of empty scores: x " << x.rows() << "x" << x.cols() << ", y " << y.rows() << "x"
      << y.cols();
  double sum = 0.0;
  for (Eigen::Index task = 0; task < x.cols(); ++task) {
    sum += PairwiseProbabilityOfImprovement(
        absl::MakeConstSpan(x.col(task).data(), static_cast<size_t>(x.rows())),
        absl::MakeConstSpan(y.col(task).data(), static_cast<size_t>(y.rows())));
  }
  return sum / static_cast<double>(x.cols());
}

IntervalEstimate ProbabilityOfImprovementCi(const ScoreMatrix& x, const ScoreMatrix& y,
                                            const BootstrapOptions& options) {
  const double point = ProbabilityOfImprovement(x, y);
  CheckBootstrapOptions(options);
  // independent streams for the two methods' resamples
  Rng rng_x = Rng(options.seed).Fork(0);
  Rng rng_y = Rng(options.seed).Fork(1);
  ScoreMatrix resample_x(x.rows(), x.cols());
  ScoreMatrix resample_y(y.rows(), y.cols());
  std::vector<double> replicates(static_cast<size_t>(options.reps));
  for (double& replicate : replicates) {
    ResampleWithinTasks(x, rng_x, resample_x);
    ResampleWithinTasks(y, rng_y, resample_y);
    replicate = ProbabilityOfImprovement(resample_x, resample_y);
  }
  return Summarise(point, std::move(replicates), options.confidence);
}

}  // namespace ctxrl::eval
