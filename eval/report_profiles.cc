#include "eval/report_profiles.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "eval/report_csv.h"
#include "eval/report_table.h"
#include "eval/statistics.h"

namespace ctxrl::eval {

std::vector<double> ProfileThresholds(int count) {
  CTXRL_CHECK_GE(count, 2) << "profile thresholds";
  std::vector<double> taus(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) taus[static_cast<size_t>(i)] = i / static_cast<double>(count - 1);
  taus.back() = 1.0;
  return taus;
}

std::vector<double> FractionsAbove(const ScoreMatrix& scores, const std::vector<double>& taus) {
  CTXRL_CHECK_GT(scores.size(), 0) << "profile of an empty score matrix";
  std::vector<double> fractions(taus.size(), 0.0);
  std::vector<double> column(static_cast<size_t>(scores.rows()));
  for (Eigen::Index task = 0; task < scores.cols(); ++task) {
    for (Eigen::Index run = 0; run < scores.rows(); ++run) {
      column[static_cast<size_t>(run)] = scores(run, task);
    }
    // a NaN score is above no threshold (and must stay out of the sort)
    const auto numbers_end =
        std::partition(column.begin(), column.end(), [](double v) { return !std::isnan(v); });
    std::sort(column.begin(), numbers_end);
    for (size_t t = 0; t < taus.size(); ++t) {
      const auto above = numbers_end - std::upper_bound(column.begin(), numbers_end, taus[t]);
      fractions[t] += static_cast<double>(above) / static_cast<double>(column.size());
    }
  }
  for (double& fraction : fractions) fraction /= static_cast<double>(scores.cols());
  return fractions;
}

std::vector<ProfileRow> PerformanceProfile(const std::string& set, const std::string& method,
                                           const ScoreMatrix& scores,
                                           const std::vector<double>& taus,
                                           const BootstrapOptions& bootstrap) {
  // one resample per replicate serves every tau: the aggregate records the whole profile
  std::vector<std::vector<double>> replicates(taus.size());
  for (std::vector<double>& r : replicates) r.reserve(static_cast<size_t>(bootstrap.reps));
  StratifiedBootstrapReplicates(
      scores,
      [&](const ScoreMatrix& resample) {
        const std::vector<double> fractions = FractionsAbove(resample, taus);
        for (size_t t = 0; t < taus.size(); ++t) replicates[t].push_back(fractions[t]);
        return 0.0;
      },
      bootstrap);
  const std::vector<double> fractions = FractionsAbove(scores, taus);
  const double tail = 100.0 * (1.0 - bootstrap.confidence) / 2.0;
  std::vector<ProfileRow> rows;
  for (size_t t = 0; t < taus.size(); ++t) {
    ProfileRow row;
    row.set = set;
    row.method = method;
    row.tau = taus[t];
    row.fraction = fractions[t];
    row.lower = Percentile(replicates[t], tail);
    row.upper = Percentile(replicates[t], 100.0 - tail);
    row.num_runs = static_cast<int>(scores.rows());
    row.num_envs = static_cast<int>(scores.cols());
    rows.push_back(row);
  }
  return rows;
}

std::string ProfilesCsv(const std::vector<ProfileRow>& rows) {
  ReportTable table({"set", "method", "tau", "fraction", "lower", "upper", "num_runs", "num_envs"});
  for (const ProfileRow& r : rows) {
    table.AddRow({r.set, r.method, CsvNumber(r.tau), CsvNumber(r.fraction), CsvNumber(r.lower),
                  CsvNumber(r.upper), absl::StrCat(r.num_runs), absl::StrCat(r.num_envs)});
  }
  return table.Csv();
}

}  // namespace ctxrl::eval
