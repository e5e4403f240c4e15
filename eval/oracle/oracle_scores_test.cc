#include "eval/oracle/oracle_scores.h"

#include <cstdlib>
#include <filesystem>
#include <string>

#include "absl/status/status.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "eval/oracle/oracle.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/" + name;
}

OracleScores TwoRows() {
  OracleScores scores;
  OracleRow* row = scores.add_rows();
  row->set_env("di");
  row->set_set(results::CONTEXT_SET_TRAIN);
  row->set_aer(85.715);
  row->set_controller("di_reachability_planner");
  row->set_episodes_per_context(10);
  row = scores.add_rows();
  row->set_env("ode");
  row->set_set(results::CONTEXT_SET_EVAL_OUT);
  row->set_aer(181.25);
  row->set_controller("ode_greedy_exact");
  row->set_episodes_per_context(10);
  return scores;
}

TEST(OracleScoresTest, WrittenScoresReadBackWithTheirHeaderComment) {
  const std::string path = TempPath("round_trip.txtpb");
  ASSERT_OK(WriteOracleScores(TwoRows(), path, "Written by: a test\nsecond line"));
  ASSERT_OK_AND_ASSIGN(const std::string text, ReadFile(path));
  EXPECT_THAT(text, StartsWith("# Written by: a test\n# second line\nrows {"));
  ASSERT_OK_AND_ASSIGN(const OracleScores read, ReadOracleScores(path));
  EXPECT_EQ(read.SerializeAsString(), TwoRows().SerializeAsString());
}

TEST(OracleScoresTest, MissingFileIsNotFoundNamingThePath) {
  const std::string path = TempPath("missing.txtpb");
  EXPECT_THAT(ReadOracleScores(path).status(),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr(path)));
}

TEST(OracleScoresTest, TextThatDoesNotParseNamesThePathAndTheLine) {
  const std::string path = TempPath("unknown_field.txtpb");
  ASSERT_OK(WriteFileAtomically(path, "# a comment\nrows { env: \"di\" score: 3 }\n"));
  EXPECT_THAT(ReadOracleScores(path).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       AllOf(HasSubstr(path), HasSubstr("line 2"), HasSubstr("score"))));
}

TEST(OracleScoresTest, InvalidRowsNameThePathTheRowAndTheProblem) {
  const struct {
    std::string text;
    std::string message;
  } cases[] = {
      {"", "no rows"},
      {"rows { set: CONTEXT_SET_TRAIN aer: 1 }", "row 0 (env '', set train): no env"},
      {"rows { env: \"di\" aer: 1 }", "row 0 (env 'di', set unspecified): no set"},
      {"rows { env: \"di\" set: CONTEXT_SET_EVAL_IN }", "set eval_in): aer missing"},
      {"rows { env: \"di\" set: CONTEXT_SET_EVAL_IN aer: nan }", "aer nan, want a finite"},
      {"rows { env: \"di\" set: CONTEXT_SET_TRAIN aer: 1 episodes_per_context: 0 }",
       "episodes_per_context 0, want >= 1"},
      {"rows { env: \"di\" set: CONTEXT_SET_TRAIN aer: 1 } "
       "rows { env: \"di\" set: CONTEXT_SET_TRAIN aer: 2 }",
       "row 1 (env 'di', set train): a second row for this env and set"},
  };
  for (const auto& c : cases) {
    const std::string path = TempPath("invalid.txtpb");
    ASSERT_OK(WriteFileAtomically(path, c.text));
    EXPECT_THAT(ReadOracleScores(path).status(),
                StatusIs(absl::StatusCode::kInvalidArgument,
                         AllOf(HasSubstr("'" + path + "'"), HasSubstr(c.message))))
        << c.text;
  }
}

TEST(OracleScoresTest, InvalidScoresAreNotWritten) {
  const std::string path = TempPath("never_written.txtpb");
  OracleScores scores = TwoRows();
  scores.mutable_rows(1)->clear_env();
  EXPECT_THAT(WriteOracleScores(scores, path),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no env")));
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
