// The start states of eval/oracle/evaluation.h against those of rl::Train: a fake agent that
// always acts the same plays a few tiny runs, and the oracle package's evaluator, with a
// controller acting the same, must give every evaluation episode the same return. On ODE a
// constant action drifts x through the reward buckets, so each return depends on its start.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"
#include "eval/oracle/evaluation.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/agent.h"
#include "rl/replay_buffer.h"
#include "rl/trainer.h"
#include "tensor/tensor.h"

namespace ctxrl::eval::oracle {
namespace {

constexpr float kAction[2] = {0.3f, -0.2f};

// Acts kAction in every instance and learns nothing; `window` sets the trainer's warm-up.
class ConstantAgent : public rl::Agent {
 public:
  explicit ConstantAgent(int window) : window_(window) {}
  std::string name() const override { return "constant"; }
  int window() const override { return window_; }
  absl::Status Update(const rl::TransitionBatch&) override { return absl::OkStatus(); }
  tensor::Tensor Act(const rl::TransitionBatch& inputs, bool) override {
    const int64_t n = inputs.observations.dim(0);
    tensor::Tensor actions = tensor::Tensor::Empty({n, 2});
    for (int64_t i = 0; i < n; ++i) {
      actions[2 * i] = kAction[0];
      actions[2 * i + 1] = kAction[1];
    }
    return actions;
  }
  absl::StatusOr<std::string> SaveState() const override { return std::string(); }
  absl::Status LoadState(absl::string_view, absl::string_view) override { return absl::OkStatus(); }

 private:
  int window_;
};

class ConstantController : public Controller {
 public:
  std::string name() const override { return "constant"; }
  absl::Status Reset(absl::Span<const double>, int) override { return absl::OkStatus(); }
  std::vector<double> Act(absl::Span<const double>) override {
    return {static_cast<double>(kAction[0]), static_cast<double>(kAction[1])};
  }
};

void ExpectSameEpisodes(int window) {
  rl::TrainerOptions options;
  options.env = "ode";
  options.seed = 5;
  options.show_progress = false;
  options.schedule.set_learning_starts(5);
  options.schedule.set_total_steps(2);
  options.evaluation.set_every(1);  // evaluations at steps 0, 1 and 2
  options.evaluation.set_episodes(3);
  options.make_agent =
      [window](const rl::AgentEnvironment&) -> absl::StatusOr<std::unique_ptr<rl::Agent>> {
    return std::make_unique<ConstantAgent>(window);
  };
  ASSERT_OK_AND_ASSIGN(const results::RunResult run, rl::Train(options));
  ASSERT_EQ(run.evaluations_size(), 3);

  const ControllerFactory constant =
      [](const std::string&, const envs::Context&) -> absl::StatusOr<std::unique_ptr<Controller>> {
    return std::make_unique<ConstantController>();
  };
  int distinct_returns = 0;
  for (int n = 0; n < run.evaluations_size(); ++n) {
    EvaluationProtocol protocol;
    protocol.run_seed = options.seed;
    protocol.evaluation_index = n;
    protocol.warm_up = window > 0;
    protocol.episodes_per_context = 3;
    ASSERT_EQ(run.evaluations(n).sets_size(), 3);
    for (int s = 0; s < 3; ++s) {
      const results::SetEvaluation& trained = run.evaluations(n).sets(s);
      ASSERT_OK_AND_ASSIGN(
          const SetReturns replayed,
          EvaluateContextSet("ode", envs::kAllContextSetKinds[s], protocol, constant));
      ASSERT_EQ(trained.contexts_size(), 20);
      for (int i = 0; i < 20; ++i) {
        ASSERT_EQ(trained.contexts(i).episode_returns_size(), 3);
        for (int e = 0; e < 3; ++e) {
          const double expected = trained.contexts(i).episode_returns(e);
          EXPECT_EQ(replayed.returns[static_cast<size_t>(i)][static_cast<size_t>(e)], expected)
              << "window " << window << ", evaluation " << n << ", set " << s << ", context " << i
              << ", episode " << e;
          distinct_returns += e > 0 && expected != trained.contexts(i).episode_returns(e - 1);
        }
      }
    }
  }
  EXPECT_GT(distinct_returns, 100);  // the returns do tell the start states apart
}

TEST(TrainerSeedingTest, SameEpisodesAsTheTrainerWithOneResetPerEpisode) {
  ExpectSameEpisodes(/*window=*/0);
}

TEST(TrainerSeedingTest, SameEpisodesAsTheTrainerWithAWarmUpBeforeEachEpisode) {
  ExpectSameEpisodes(/*window=*/3);
}

}  // namespace
}  // namespace ctxrl::eval::oracle
