#include "eval/report_heatmap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"
#include "eval/report_csv.h"
#include "eval/report_table.h"
#include "results/results.pb.h"
#include "results/scoring.h"

namespace ctxrl::eval {

std::vector<HeatmapRow> ContextHeatmap(const std::vector<const results::RunResult*>& runs) {
  CTXRL_CHECK(!runs.empty()) << "a heatmap of no runs";
  // (set, context_index, parameters as text: a NaN cannot order a key) -> the context
  struct Context {
    std::vector<std::string> names;
    std::vector<double> values;
    int64_t step = 0;
    std::vector<double> means;  // one per seed
  };
  std::map<std::tuple<int, int, std::string>, Context> contexts;
  for (const results::RunResult* run : runs) {
    // each set's last evaluation
    std::map<int, std::pair<int64_t, const results::SetEvaluation*>> last;
    for (const results::Evaluation& evaluation : run->evaluations()) {
      for (const results::SetEvaluation& set : evaluation.sets()) {
        if (set.set() == results::CONTEXT_SET_UNSPECIFIED) continue;
        auto it = last.find(set.set());
        if (it == last.end() || evaluation.step() >= it->second.first) {
          last[set.set()] = {evaluation.step(), &set};
        }
      }
    }
    for (const auto& [set, step_and_evaluation] : last) {
      for (const results::ContextReturns& context : step_and_evaluation.second->contexts()) {
        std::vector<std::string> parameters;
        for (const results::ContextValue& value : context.values()) {
          parameters.push_back(absl::StrCat(value.name(), "=", CsvNumber(value.value())));
        }
        Context& entry = contexts[{set, context.context_index(), absl::StrJoin(parameters, ";")}];
        if (entry.means.empty()) {
          for (const results::ContextValue& value : context.values()) {
            entry.names.push_back(value.name());
            entry.values.push_back(value.value());
          }
        }
        entry.step = std::max(entry.step, step_and_evaluation.first);
        entry.means.push_back(results::ContextMeanReturn(context));
      }
    }
  }
  std::vector<HeatmapRow> rows;
  for (auto& [key, context] : contexts) {
    const std::vector<double>& means = context.means;
    HeatmapRow row;
    row.env = runs.front()->env();
    row.method = runs.front()->method();
    row.set = results::ContextSetName(static_cast<results::ContextSet>(std::get<0>(key)));
    row.context_index = std::get<1>(key);
    row.names = std::move(context.names);
    row.values = std::move(context.values);
    row.step = context.step;
    double sum = 0.0;
    for (double m : means) sum += m;
    row.mean_return = sum / static_cast<double>(means.size());
    double var = 0.0;
    for (double m : means) var += (m - row.mean_return) * (m - row.mean_return);
    row.std_return = std::sqrt(var / static_cast<double>(means.size()));
    row.num_seeds = static_cast<int>(means.size());
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string HeatmapCsv(const std::vector<HeatmapRow>& rows) {
  ReportTable table({"env", "method", "set", "context_index", "context", "param_x", "x", "param_y",
                     "y", "step", "mean_return", "std_return", "num_seeds"});
  for (const HeatmapRow& r : rows) {
    std::vector<std::string> parameters;
    for (size_t i = 0; i < r.names.size(); ++i) {
      parameters.push_back(absl::StrCat(r.names[i], "=", CsvNumber(r.values[i])));
    }
    auto name = [&](size_t i) { return i < r.names.size() ? r.names[i] : std::string(); };
    auto value = [&](size_t i) { return i < r.values.size() ? CsvNumber(r.values[i]) : ""; };
    table.AddRow({r.env, r.method, r.set, absl::StrCat(r.context_index),
                  absl::StrJoin(parameters, ";"), name(0), value(0), name(1), value(1),
                  absl::StrCat(r.step), CsvNumber(r.mean_return), CsvNumber(r.std_return),
                  absl::StrCat(r.num_seeds)});
  }
  return table.Csv();
}

}  // namespace ctxrl::eval
