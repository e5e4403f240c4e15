#include "eval/oracle/oracle_scores.h"

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "results/scoring.h"

namespace ctxrl::eval::oracle {

absl::Status ValidateOracleScores(const OracleScores& scores) {
  if (scores.rows_size() == 0) return absl::InvalidArgumentError("no rows");
  std::set<std::pair<std::string, int>> seen;
  for (int i = 0; i < scores.rows_size(); ++i) {
    const OracleRow& row = scores.rows(i);
    const std::string where = absl::StrCat("row ", i, " (env '", row.env(), "', set ",
                                           results::ContextSetName(row.set()), ")");
    if (row.env().empty()) return absl::InvalidArgumentError(absl::StrCat(where, ": no env"));
    if (row.set() == results::CONTEXT_SET_UNSPECIFIED) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": no set"));
    }
    if (!row.has_aer() || !std::isfinite(row.aer())) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": aer ", row.has_aer() ? absl::StrCat(row.aer()) : "missing",
                       ", want a finite value"));
    }
    if (row.has_episodes_per_context() && row.episodes_per_context() < 1) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": episodes_per_context ",
                                                     row.episodes_per_context(), ", want >= 1"));
    }
    if (!seen.insert({row.env(), row.set()}).second) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": a second row for this env and set"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<OracleScores> ReadOracleScores(const std::string& path) {
  CTXRL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
  OracleScores scores;
  const absl::Status parsed = ParseTextProto(text, "OracleScores", &scores);
  if (!parsed.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "': ", parsed.message()));
  }
  const absl::Status valid = ValidateOracleScores(scores);
  if (!valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("'", path, "': ", valid.message()));
  }
  return scores;
}

absl::Status WriteOracleScores(const OracleScores& scores, const std::string& path,
                               const std::string& header) {
  const absl::Status valid = ValidateOracleScores(scores);
  if (!valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("not writing '", path, "': ", valid.message()));
  }
  std::string text;
  if (!header.empty()) {
    for (absl::string_view line : absl::StrSplit(header, '\n')) {
      absl::StrAppend(&text, "# ", line, "\n");
    }
  }
  absl::StrAppend(&text, TextProtoString(scores));
  return WriteFileAtomically(path, text);
}

}  // namespace ctxrl::eval::oracle
