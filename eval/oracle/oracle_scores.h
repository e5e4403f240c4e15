// File: eval/oracle/oracle_scores.h
//
// The oracle scores file: an OracleScores (eval/oracle/oracle.proto) in protobuf text format,
// optionally headed by '#' comment lines (the one //eval/oracle:oracle_aer writes names the
// command that wrote it), as in eval/reproduction/oracle.txtpb.
//
//   CTXRL_ASSIGN_OR_RETURN(OracleScores scores,
//                          ReadOracleScores("eval/reproduction/oracle.txtpb"));
#ifndef CTXRL_EVAL_ORACLE_ORACLE_SCORES_H_
#define CTXRL_EVAL_ORACLE_ORACLE_SCORES_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "eval/oracle/oracle.pb.h"

namespace ctxrl::eval::oracle {

// InvalidArgument naming the row (index, env, set) and the field when a row has no env, an
// unspecified set, no or a non-finite aer, episodes_per_context < 1 (when set), or repeats an
// (env, set) pair; or when there are no rows.
absl::Status ValidateOracleScores(const OracleScores& scores);

// Reads, parses and validates the file at `path`. Errors name the path: ReadFile's (NotFound
// for a missing file, ...), InvalidArgument with the parser's line and column for text that
// does not parse (an unknown field, say), or ValidateOracleScores's message.
absl::StatusOr<OracleScores> ReadOracleScores(const std::string& path);

// Writes `scores` to `path` atomically (base/file_io.h WriteFileAtomically), in text format,
// after `header` as '#' comment lines (one per line of `header`; none when empty). Errors:
// ValidateOracleScores's, and WriteFileAtomically's, naming the path.
absl::Status WriteOracleScores(const OracleScores& scores, const std::string& path,
                               const std::string& header = "");

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_ORACLE_SCORES_H_
