#include "eval/oracle/evaluation.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/fake_env.h"
#include "envs/vector_env.h"
#include "eval/oracle/controller.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::eval::oracle {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A FakeEnv that logs the seed of every Reset into a list the test owns.
class RecordingEnv : public envs::Env {
 public:
  RecordingEnv(envs::FakeEnvOptions options, std::vector<uint64_t>* seeds)
      : env_(options), seeds_(seeds) {}
  const envs::EnvSpec& spec() const override { return env_.spec(); }
  absl::Status SetContext(const envs::Context& context) override {
    return env_.SetContext(context);
  }
  const envs::Context& context() const override { return env_.context(); }
  absl::StatusOr<envs::TimeStep> Reset(uint64_t seed) override {
    seeds_->push_back(seed);
    return env_.Reset(seed);
  }
  absl::StatusOr<envs::TimeStep> Step(absl::Span<const double> action) override {
    return env_.Step(action);
  }

 private:
  envs::FakeEnv env_;
  std::vector<uint64_t>* seeds_;
};

// Acts `action` always.
class ConstantController : public Controller {
 public:
  explicit ConstantController(std::vector<double> action) : action_(std::move(action)) {}
  std::string name() const override { return "constant"; }
  absl::Status Reset(absl::Span<const double>, int) override { return absl::OkStatus(); }
  std::vector<double> Act(absl::Span<const double>) override { return action_; }

 private:
  std::vector<double> action_;
};

TEST(EvaluationTest, EpisodeSeedsFollowTheTrainersRule) {
  EvaluationProtocol protocol;
  protocol.run_seed = 3;
  protocol.evaluation_index = 2;
  protocol.episodes_per_context = 10;
  const uint64_t eval_seed = MixBits(uint64_t{3} ^ 0x6576616c5f736565ULL);
  EXPECT_EQ(EvaluationSeed(3), eval_seed);
  // two resets per episode: evaluations 0 and 1 used 40 counters, the episode is reset k = 1
  protocol.warm_up = true;
  EXPECT_EQ(EvaluationEpisodeSeed(protocol, 1, 4, 7), envs::EpisodeSeed(eval_seed, 1, 4, 55));
  protocol.warm_up = false;
  EXPECT_EQ(EvaluationEpisodeSeed(protocol, 1, 4, 7), envs::EpisodeSeed(eval_seed, 1, 4, 27));
  protocol.evaluation_index = 0;
  EXPECT_EQ(EvaluationEpisodeSeed(protocol, 2, 0, 0), envs::EpisodeSeed(eval_seed, 2, 0, 0));
}

TEST(EvaluationTest, AerIsTheMeanOverContextsOfMeanReturnsComputedByHand) {
  // FakeEnv: reward = the summed clipped action, 10 steps; the controller of gain g acts
  // (0.1 g, 0.2 g), each element clipped to [-1, 1]
  envs::FakeEnvOptions options;
  options.episode_length = 10;
  options.action_dim = 2;
  std::vector<uint64_t> seeds;
  const EnvFactory make_env = [&]() -> absl::StatusOr<std::unique_ptr<envs::Env>> {
    return std::make_unique<RecordingEnv>(options, &seeds);
  };
  const ControllerFactory make_controller =
      [](const std::string& env,
         const envs::Context& context) -> absl::StatusOr<std::unique_ptr<Controller>> {
    EXPECT_EQ(env, "fake");
    const double g = context.Get("gain", 0.0);
    return std::make_unique<ConstantController>(std::vector<double>{0.1 * g, 0.2 * g});
  };
  EvaluationProtocol protocol;
  protocol.run_seed = 11;
  protocol.evaluation_index = 1;
  protocol.warm_up = false;
  protocol.episodes_per_context = 3;
  const std::vector<envs::Context> contexts = {
      {{{"gain", 1.0}}}, {{{"gain", 2.0}}}, {{{"gain", 7.5}}}};
  ASSERT_OK_AND_ASSIGN(const SetReturns set,
                       EvaluateContexts(make_env, "fake", contexts,
                                        /*set_stream=*/2, protocol, make_controller));
  ASSERT_EQ(set.returns.size(), 3u);
  // 10 steps of 0.3, of 0.6, and of min(0.75, 1) + min(1.5, 1) = 1.75
  for (int e = 0; e < 3; ++e) {
    EXPECT_NEAR(set.returns[0][static_cast<size_t>(e)], 3.0, 1e-12);
    EXPECT_NEAR(set.returns[1][static_cast<size_t>(e)], 6.0, 1e-12);
    EXPECT_NEAR(set.returns[2][static_cast<size_t>(e)], 17.5, 1e-12);
  }
  EXPECT_NEAR(set.aer, (3.0 + 6.0 + 17.5) / 3, 1e-12);
  EXPECT_EQ(set.controller, "constant");
  // each context's episodes reset with its own seeds, in order, from evaluation 1 on
  ASSERT_EQ(seeds.size(), 9u);
  const uint64_t eval_seed = EvaluationSeed(11);
  EXPECT_THAT(
      std::vector<uint64_t>(seeds.begin(), seeds.begin() + 3),
      ElementsAre(envs::EpisodeSeed(eval_seed, 2, 0, 3), envs::EpisodeSeed(eval_seed, 2, 0, 4),
                  envs::EpisodeSeed(eval_seed, 2, 0, 5)));
  EXPECT_EQ(seeds[8], envs::EpisodeSeed(eval_seed, 2, 2, 5));
}

TEST(EvaluationTest, ContextSetsComeFromTheEnvsSetsWithTheirStreams) {
  const ControllerFactory zero =
      [](const std::string&, const envs::Context&) -> absl::StatusOr<std::unique_ptr<Controller>> {
    return std::make_unique<ConstantController>(std::vector<double>{0.0, 0.0});
  };
  EvaluationProtocol protocol;
  protocol.episodes_per_context = 2;
  ASSERT_OK_AND_ASSIGN(const SetReturns set,
                       EvaluateContextSet("ode", envs::ContextSetKind::kEvalOut, protocol, zero));
  ASSERT_OK_AND_ASSIGN(const std::vector<envs::Context> expected,
                       envs::MakeContextSet("ode", envs::ContextSetKind::kEvalOut));
  ASSERT_EQ(set.contexts.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(set.contexts[i].ToString(), expected[i].ToString());
  ASSERT_EQ(set.returns[0].size(), 2u);
  EXPECT_GE(set.aer, 0.0);
  EXPECT_LE(set.aer, 200.0);
}

TEST(EvaluationTest, ErrorsNameTheContextAndBadProtocolsTheField) {
  const ControllerFactory failing =
      [](const std::string&,
         const envs::Context& context) -> absl::StatusOr<std::unique_ptr<Controller>> {
    if (context.Get("gain", 0.0) > 1.5) return absl::InvalidArgumentError("no controller");
    return std::make_unique<ConstantController>(std::vector<double>{0.0, 0.0});
  };
  const EnvFactory make_env = []() -> absl::StatusOr<std::unique_ptr<envs::Env>> {
    return std::make_unique<envs::FakeEnv>();
  };
  EvaluationProtocol protocol;
  EXPECT_THAT(EvaluateContexts(make_env, "fake", {{{{"gain", 1.0}}}, {{{"gain", 2.0}}}}, 0,
                               protocol, failing)
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("fake context 1 (gain=2): no controller")));
  EXPECT_THAT(EvaluateContexts(make_env, "fake", {}, 0, protocol, failing).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("no contexts")));
  protocol.episodes_per_context = 0;
  EXPECT_THAT(ValidateEvaluationProtocol(protocol),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("episodes_per_context = 0")));
  protocol.episodes_per_context = 10;
  protocol.evaluation_index = -1;
  EXPECT_THAT(ValidateEvaluationProtocol(protocol),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("evaluation_index = -1")));
  EXPECT_THAT(
      EvaluateContextSet("cartpol", envs::ContextSetKind::kTrain, EvaluationProtocol{}, failing)
          .status(),
      StatusIs(absl::StatusCode::kNotFound, HasSubstr("cartpol")));
}

}  // namespace
}  // namespace ctxrl::eval::oracle
