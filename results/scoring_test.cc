#include "results/scoring.h"

#include "gtest/gtest.h"
#include "results/results.pb.h"

namespace ctxrl::results {
namespace {

TEST(ScoringTest, AverageEpisodicReturnAveragesContexts) {
  EXPECT_DOUBLE_EQ(AverageEpisodicReturn({10.0, 20.0, 60.0}), 30.0);
}

TEST(ScoringTest, RunScoreTakesTheMaximumOfTheLastTwoEvaluationsOnly) {
  EXPECT_DOUBLE_EQ(RunScore({1.0, 5.0, 3.0}), 5.0);
  EXPECT_DOUBLE_EQ(RunScore({1.0, 3.0, 5.0}), 5.0);
  // an early peak does not count
  EXPECT_DOUBLE_EQ(RunScore({9.0, 2.0, 4.0}), 4.0);
  EXPECT_DOUBLE_EQ(RunScore({7.0}), 7.0);
}

TEST(ScoringTest, SetAverageReturnWeighsContextsEquallyWhateverTheirEpisodeCounts) {
  SetEvaluation set;
  ContextReturns* a = set.add_contexts();
  a->add_episode_returns(10.0);
  a->add_episode_returns(30.0);  // mean 20
  set.add_contexts()->add_episode_returns(60.0);
  EXPECT_DOUBLE_EQ(ContextMeanReturn(set.contexts(0)), 20.0);
  EXPECT_DOUBLE_EQ(SetAverageReturn(set), 40.0);
}

TEST(ScoringTest, ACompactedContextScoresByItsStoredMean) {
  SetEvaluation set;
  ContextReturns* compacted = set.add_contexts();
  compacted->set_mean_return(20.0);
  compacted->set_num_episodes(10);
  set.add_contexts()->add_episode_returns(60.0);
  EXPECT_DOUBLE_EQ(ContextMeanReturn(set.contexts(0)), 20.0);
  EXPECT_DOUBLE_EQ(SetAverageReturn(set), 40.0);
}

TEST(ScoringTest, SetNamesAreThePapersInItsOrder) {
  std::vector<std::string> names;
  for (ContextSet set : PaperContextSets()) names.push_back(ContextSetName(set));
  EXPECT_EQ(names, (std::vector<std::string>{"train", "eval_in", "eval_out"}));
  EXPECT_EQ(ContextSetName(CONTEXT_SET_UNSPECIFIED), "unspecified");
}

}  // namespace
}  // namespace ctxrl::results
