#include "eval/report_diagnostics.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "eval/report_csv.h"
#include "eval/report_table.h"
#include "results/results.pb.h"

namespace ctxrl::eval {

absl::StatusOr<bool> ReadDiagnostics(const results::RunResult& run,
                                     std::vector<DiagnosticsSeries>& series) {
  const results::TrainingDiagnostics& diagnostics = run.diagnostics();
  if (diagnostics.names().empty() || diagnostics.updates().empty()) return false;
  const int64_t expected = int64_t{diagnostics.names_size()} * diagnostics.updates_size();
  if (diagnostics.values_size() != expected) {
    return absl::InvalidArgumentError(
        absl::StrCat("run (", run.env(), ", ", run.method(), ", seed ", run.seed(), ") has ",
                     diagnostics.values_size(), " diagnostics values; expected updates x names = ",
                     diagnostics.updates_size(), " x ", diagnostics.names_size()));
  }
  DiagnosticsSeries s;
  s.env = run.env();
  s.method = run.method();
  s.seed = run.seed();
  s.names.assign(diagnostics.names().begin(), diagnostics.names().end());
  s.updates.assign(diagnostics.updates().begin(), diagnostics.updates().end());
  s.values.assign(diagnostics.values().begin(), diagnostics.values().end());
  series.push_back(std::move(s));
  return true;
}

std::string DiagnosticsCsv(const std::vector<DiagnosticsSeries>& series) {
  ReportTable table({"env", "method", "seed", "update", "name", "value"});
  for (const DiagnosticsSeries& s : series) {
    const std::string seed = absl::StrCat(s.seed);
    for (size_t row = 0; row < s.updates.size(); ++row) {
      const std::string update = absl::StrCat(s.updates[row]);
      for (size_t column = 0; column < s.names.size(); ++column) {
        table.AddRow({s.env, s.method, seed, update, s.names[column],
                      CsvNumber(s.values[row * s.names.size() + column])});
      }
    }
  }
  return table.Csv();
}

}  // namespace ctxrl::eval
