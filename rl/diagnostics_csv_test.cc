#include "rl/diagnostics_csv.h"

#include <string>

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::rl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

DiagnosticsTiming At(int64_t update) {
  DiagnosticsTiming timing;
  timing.update = update;
  timing.vector_step = 100 + update;
  timing.wall_seconds = 0.5 * static_cast<double>(update);
  timing.env_steps_per_second = 4000;
  timing.updates_per_second = 200;
  return timing;
}

TEST(DiagnosticsCsvTest, RowsFollowAHeaderOfTheTimingAndTheAgentsNames) {
  const std::string path = ::testing::TempDir() + "/rows.csv";
  ASSERT_OK_AND_ASSIGN(DiagnosticsCsv csv, DiagnosticsCsv::Open(path, 0));
  ASSERT_OK(csv.Append(At(10), {{"critic_loss", 1.5}, {"alpha", 0.25}}));
  ASSERT_OK(csv.Append(At(20), {{"critic_loss", 0.75}, {"alpha", 0.125}}));
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(path));
  EXPECT_EQ(text,
            "update,vector_step,wall_seconds,env_steps_per_second,updates_per_second,"
            "critic_loss,alpha\n"
            "10,110,5.000,4000.0,200.00,1.5,0.25\n"
            "20,120,10.000,4000.0,200.00,0.75,0.125\n");
  EXPECT_THAT(csv.Append(At(30), {{"actor_loss", 1.0}, {"alpha", 0.1}}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("critic_loss,alpha")));
}

TEST(DiagnosticsCsvTest, AResumedRunDropsTheRowsPastItsStateAndATornLine) {
  const std::string path = ::testing::TempDir() + "/resumed.csv";
  {
    ASSERT_OK_AND_ASSIGN(DiagnosticsCsv csv, DiagnosticsCsv::Open(path, 0));
    for (int64_t update : {10, 20, 30}) ASSERT_OK(csv.Append(At(update), {{"loss", 1.0}}));
  }
  ASSERT_OK_AND_ASSIGN(std::string before, ReadFile(path));
  ASSERT_OK(WriteFileAtomically(path, before + "40,140,2"));  // a process died mid-line
  ASSERT_OK_AND_ASSIGN(DiagnosticsCsv resumed, DiagnosticsCsv::Open(path, 20));
  ASSERT_OK(resumed.Append(At(30), {{"loss", 2.0}}));
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile(path));
  EXPECT_EQ(text,
            "update,vector_step,wall_seconds,env_steps_per_second,updates_per_second,loss\n"
            "10,110,5.000,4000.0,200.00,1\n"
            "20,120,10.000,4000.0,200.00,1\n"
            "30,130,15.000,4000.0,200.00,2\n");
  // a fresh run starts the file anew
  ASSERT_OK_AND_ASSIGN(DiagnosticsCsv fresh, DiagnosticsCsv::Open(path, 0));
  ASSERT_OK_AND_ASSIGN(std::string empty, ReadFile(path));
  EXPECT_EQ(empty, "");
}

TEST(DiagnosticsCsvTest, AnUnwritablePathIsNamed) {
  EXPECT_THAT(DiagnosticsCsv::Open("/no/such/dir/run.csv", 0).status(),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("/no/such/dir/run.csv")));
}

}  // namespace
}  // namespace ctxrl::rl
