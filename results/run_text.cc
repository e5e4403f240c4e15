#include "results/run_text.h"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "results/results.pb.h"
#include "results/scoring.h"

namespace ctxrl::results {
namespace {

// "12.5 s", "3.2 min", "1.5 h": wall times span seconds (tests) to a day (full runs).
std::string Duration(double seconds) {
  if (seconds < 120) return absl::StrFormat("%.1f s", seconds);
  if (seconds < 7200) return absl::StrFormat("%.1f min", seconds / 60);
  return absl::StrFormat("%.2f h", seconds / 3600);
}

// The set's AER, or nothing when scoring.h's preconditions do not hold: the file is input,
// and a malformed set must not abort the program.
std::optional<double> Aer(const SetEvaluation& set) {
  if (set.contexts_size() == 0) return std::nullopt;
  for (const ContextReturns& context : set.contexts()) {
    if (context.episode_returns_size() == 0 && context.num_episodes() <= 0) return std::nullopt;
  }
  return SetAverageReturn(set);
}

void AppendField(std::string* out, absl::string_view name, absl::string_view value) {
  absl::StrAppendFormat(out, "%-12s%s\n", name, value);
}

std::string ProvenanceText(const Provenance& p) {
  std::string out;
  AppendField(&out, "provenance",
              absl::StrCat("commit ", p.commit().empty() ? "?" : p.commit(),
                           p.dirty() ? " (uncommitted changes)" : "", "; variant ",
                           p.variant().empty() ? "?" : p.variant()));
  AppendField(&out, "", absl::StrCat(p.segments(), " segment(s), wall ", Duration(p.wall_seconds()),
                                     ", cpu ", Duration(p.cpu_seconds()), "; ", p.started(),
                                     " to ", p.finished()));
  if (!p.cpu().empty()) AppendField(&out, "", absl::StrCat("cpu: ", p.cpu()));
  if (!p.build().empty()) AppendField(&out, "", absl::StrCat("build: ", p.build()));
  if (!p.command().empty()) AppendField(&out, "", absl::StrCat("command: ", p.command()));
  return out;
}

std::string HeaderText(const RunResult& result) {
  std::string out;
  AppendField(&out, "env", result.env());
  AppendField(&out, "method", result.method());
  AppendField(&out, "seed", absl::StrCat(result.seed()));
  // ResultsDir's reading: only a complete run counts in a report
  AppendField(&out, "complete",
              result.complete() ? "yes"
                                : "no: a partial result (a run stopped by an error or still "
                                  "going, or a truncated file); reports skip it");
  const std::string version =
      result.ctxrl_version().empty() ? "" : absl::StrCat(" (ctxrl ", result.ctxrl_version(), ")");
  AppendField(&out, "commit",
              absl::StrCat(result.ctxrl_commit().empty() ? "not recorded" : result.ctxrl_commit(),
                           version));
  AppendField(&out, "wall time", Duration(result.wall_time_seconds()));
  std::string holds = absl::StrCat(result.evaluations_size(), " evaluations");
  if (result.evaluations_size() > 0) {
    absl::StrAppend(&holds, " (steps ", result.evaluations(0).step(), " to ",
                    result.evaluations(result.evaluations_size() - 1).step(), ")");
  }
  absl::StrAppend(&holds, ", ", result.learning_curve_size(), " learning-curve points, ",
                  result.representations_size(), " sets of z samples");
  AppendField(&out, "holds", holds);
  if (result.has_provenance()) out += ProvenanceText(result.provenance());
  return out;
}

std::string ConfigText(const RunResult& result) {
  std::string out = "config\n";
  if (result.config_text().empty()) return out + "  (not recorded)\n";
  for (absl::string_view line : absl::StrSplit(result.config_text(), '\n', absl::SkipEmpty())) {
    absl::StrAppend(&out, "  ", line, "\n");
  }
  return out;
}

std::string AerTableText(const RunResult& result) {
  // the columns: every set that some evaluation holds, in paper order, then any other
  std::vector<ContextSet> columns;
  std::vector<ContextSet> candidates = PaperContextSets();
  candidates.push_back(CONTEXT_SET_UNSPECIFIED);
  for (ContextSet set : candidates) {
    bool held = false;
    for (const Evaluation& evaluation : result.evaluations()) {
      for (const SetEvaluation& s : evaluation.sets()) held = held || s.set() == set;
    }
    if (held) columns.push_back(set);
  }
  std::string out =
      "AER (mean over a set's contexts of each one's mean episode return); score: the better of "
      "the last two\n";
  if (columns.empty()) return out + "  (no evaluations)\n";
  absl::StrAppendFormat(&out, "%10s", "step");
  for (ContextSet set : columns) absl::StrAppendFormat(&out, " %10s", ContextSetName(set));
  out += "\n";
  std::vector<std::vector<double>> aer(columns.size());
  for (const Evaluation& evaluation : result.evaluations()) {
    absl::StrAppendFormat(&out, "%10d", evaluation.step());
    for (size_t c = 0; c < columns.size(); ++c) {
      std::optional<double> value;
      for (const SetEvaluation& set : evaluation.sets()) {
        if (set.set() == columns[c]) value = Aer(set);
      }
      if (value.has_value()) aer[c].push_back(*value);
      out += value.has_value() ? absl::StrFormat(" %10.2f", *value) : absl::StrFormat(" %10s", "-");
    }
    out += "\n";
  }
  absl::StrAppendFormat(&out, "%10s", "score");
  for (const std::vector<double>& per_evaluation : aer) {
    out += per_evaluation.empty() ? absl::StrFormat(" %10s", "-")
                                  : absl::StrFormat(" %10.2f", RunScore(per_evaluation));
  }
  return out + "\n";
}

}  // namespace

std::string RunResultText(const RunResult& result) {
  return absl::StrCat(HeaderText(result), ConfigText(result), AerTableText(result));
}

}  // namespace ctxrl::results
