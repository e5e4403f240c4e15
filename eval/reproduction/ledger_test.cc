#include "eval/reproduction/ledger.h"

#include <string>

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results_io.h"
#include "results/scoring.h"

namespace ctxrl::eval::reproduction {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

constexpr char kTwoSegments[] = R"pb(
  segment {
    commit: "abc" build: "opt" cpu: "AMD EPYC" variant: "default" command: "train --seed=0"
    started: "2026-12-24T10:00:00Z" finished: "2026-12-24T10:30:00Z"
    wall_seconds: 1800 cpu_seconds: 1790 exit_code: 0
  }
  segment {
    commit: "abc" build: "opt" cpu: "Intel Xeon" variant: "default" command: "train --seed=0"
    started: "2026-12-25T09:00:00Z" finished: "2026-12-25T09:10:00Z"
    wall_seconds: 600 cpu_seconds: 590 exit_code: 0
  }
)pb";

results::RunResult TwoEvaluationRun() {
  results::RunResult run;
  run.set_env("di");
  run.set_method("DMA*-SH");
  run.set_seed(3);
  run.set_complete(true);
  for (int step : {0, 5000}) {
    results::Evaluation* evaluation = run.add_evaluations();
    evaluation->set_step(step);
    for (results::ContextSet set : results::PaperContextSets()) {
      results::SetEvaluation* s = evaluation->add_sets();
      s->set_set(set);
      for (int c = 0; c < 2; ++c) {
        results::ContextReturns* context = s->add_contexts();
        context->set_context_index(c);
        context->add_episode_returns(step / 100.0 + c);
        context->add_episode_returns(step / 100.0 + c + 3.0);
      }
    }
    for (results::ContextSet set : {results::CONTEXT_SET_TRAIN, results::CONTEXT_SET_EVAL_IN}) {
      results::RepresentationSamples* samples = run.add_representations();
      samples->set_step(step);
      samples->set_set(set);
    }
  }
  return run;
}

TEST(LedgerTest, ProvenanceSumsTheSegmentsAndNamesEveryCpu) {
  ASSERT_OK_AND_ASSIGN(Segments segments, ParseSegments(kTwoSegments));
  ASSERT_OK_AND_ASSIGN(results::Provenance provenance, ProvenanceFromSegments(segments));
  EXPECT_EQ(provenance.commit(), "abc");
  EXPECT_EQ(provenance.segments(), 2);
  EXPECT_DOUBLE_EQ(provenance.wall_seconds(), 2400.0);
  EXPECT_DOUBLE_EQ(provenance.cpu_seconds(), 2380.0);
  EXPECT_EQ(provenance.cpu(), "AMD EPYC, Intel Xeon");
  EXPECT_EQ(provenance.started(), "2026-12-24T10:00:00Z");
  EXPECT_EQ(provenance.finished(), "2026-12-25T09:10:00Z");
  EXPECT_FALSE(provenance.dirty());
}

TEST(LedgerTest, SegmentsOfAnotherBinaryOrAFailedLastSegmentAreRefused) {
  ASSERT_OK_AND_ASSIGN(Segments segments, ParseSegments(kTwoSegments));
  segments.mutable_segment(1)->set_commit("def");
  EXPECT_THAT(ProvenanceFromSegments(segments),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("commit def")));
  segments.mutable_segment(1)->set_commit("abc");
  segments.mutable_segment(1)->set_exit_code(1);
  EXPECT_THAT(ProvenanceFromSegments(segments),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exited with 1")));
  EXPECT_THAT(ProvenanceFromSegments(Segments()),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no segment")));
  EXPECT_THAT(ParseSegments("segment { no_such_field: 1 }"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no_such_field")));
}

TEST(LedgerTest, CompactingKeepsEveryScoreAndTheLastRepresentationOfEachSet) {
  const results::RunResult run = TwoEvaluationRun();
  const results::RunResult compact = Compact(run);
  ASSERT_EQ(compact.evaluations_size(), 2);
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s < 3; ++s) {
      const results::SetEvaluation& set = compact.evaluations(e).sets(s);
      EXPECT_EQ(set.contexts(0).episode_returns_size(), 0);
      EXPECT_EQ(set.contexts(0).num_episodes(), 2);
      EXPECT_EQ(results::SetAverageReturn(set),
                results::SetAverageReturn(run.evaluations(e).sets(s)));
    }
  }
  ASSERT_EQ(compact.representations_size(), 2);
  EXPECT_EQ(compact.representations(0).step(), 5000);
  EXPECT_EQ(compact.representations(0).set(), results::CONTEXT_SET_TRAIN);
  EXPECT_EQ(compact.representations(1).set(), results::CONTEXT_SET_EVAL_IN);
  EXPECT_LT(compact.ByteSizeLong(), run.ByteSizeLong());
}

TEST(LedgerTest, AnEntryCarriesItsProvenanceAndReadsBack) {
  ASSERT_OK_AND_ASSIGN(Segments segments, ParseSegments(kTwoSegments));
  ASSERT_OK_AND_ASSIGN(results::RunResult entry, MakeLedgerEntry(TwoEvaluationRun(), segments));
  EXPECT_EQ(entry.provenance().commit(), "abc");
  EXPECT_EQ(entry.ctxrl_commit(), "abc");
  const std::string ledger = ::testing::TempDir() + "/ledger_round_trip";
  ASSERT_OK_AND_ASSIGN(std::string path, WriteLedgerEntry(entry, ledger));
  EXPECT_EQ(path, ledger + "/di/di__DMA-star-SH__seed3.runresult.pb");
  ASSERT_OK_AND_ASSIGN(Ledger read, ReadLedger(ledger));
  ASSERT_EQ(read.runs.size(), 1u);
  EXPECT_TRUE(read.skipped.empty());
  EXPECT_EQ(read.runs[0].SerializeAsString(), entry.SerializeAsString());
}

TEST(LedgerTest, AnIncompleteRunOrAVariantTheLabelDoesNotNameIsRefused) {
  ASSERT_OK_AND_ASSIGN(Segments segments, ParseSegments(kTwoSegments));
  results::RunResult run = TwoEvaluationRun();
  run.set_complete(false);
  EXPECT_THAT(MakeLedgerEntry(run, segments),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("not complete")));
  run.set_complete(true);
  segments.mutable_segment(0)->set_variant("mask0.4");
  segments.mutable_segment(1)->set_variant("mask0.4");
  EXPECT_THAT(MakeLedgerEntry(run, segments),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'mask0.4'")));
  run.set_method("DMA*-SH [mask0.4]");
  EXPECT_OK(MakeLedgerEntry(run, segments).status());
}

TEST(LedgerTest, AMethodLabelSplitsIntoMethodAndVariant) {
  EXPECT_EQ(SplitMethodLabel("DMA*-SH [mask0.4]").method, "DMA*-SH");
  EXPECT_EQ(SplitMethodLabel("DMA*-SH [mask0.4]").variant, "mask0.4");
  EXPECT_EQ(SplitMethodLabel("Amago (reduced)").method, "Amago (reduced)");
  EXPECT_EQ(SplitMethodLabel("Amago (reduced)").variant, "default");
}

TEST(LedgerTest, AMissingLedgerIsNotFound) {
  EXPECT_THAT(ReadLedger("/no/such/ledger"), StatusIs(absl::StatusCode::kNotFound, HasSubstr("/no/such/ledger")));
}

}  // namespace
}  // namespace ctxrl::eval::reproduction
