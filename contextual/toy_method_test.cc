// A method that exists only in this test target: it appends a constant feature to the input of
// every network. It registers itself as a real method does (contextual/method_registry.h), and
// nothing in contextual/ names it; the registry then finds it by name, lists it where it lists
// the others, and the trainer trains it like any of them.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "autodiff/var.h"
#include "base/status_matchers.h"
#include "contextual/method_config.pb.h"
#include "contextual/run_config.pb.h"
#include "contextual/method_registry.h"
#include "contextual/registry.h"
#include "envs/context_sets.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "results/results.pb.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "rl/trainer.h"
#include "tensor/tensor.h"

namespace ctxrl::contextual {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

// How many times the trainer updated a toy method (all of them, in this process).
int toy_updates = 0;

// features = 1 for every row and every network: SAC's networks are one input wider.
class ConstantFeatureMethod final : public rl::ContextMethod {
 public:
  explicit ConstantFeatureMethod(std::string name) : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  rl::ConditioningSpec spec() const override {
    rl::ConditioningSpec spec;
    spec.feature_dim = 1;
    return spec;
  }
  std::vector<tensor::Tensor> ConditioningInputs(const rl::TransitionBatch& batch,
                                                 bool /*training*/) override {
    return {tensor::Tensor::Full({batch.observations.dim(0), 1}, 1.0f)};
  }
  absl::StatusOr<rl::MethodUpdate> Update(const rl::TransitionBatch& batch) override {
    ++toy_updates;
    return rl::MethodUpdate{0.0, ConditioningInputs(batch, /*training=*/true)};
  }
  rl::Conditioning Condition(rl::SacNetwork /*network*/,
                             absl::Span<const autodiff::Var> inputs) const override {
    return {inputs[0], {}};
  }

 private:
  std::string name_;
};

absl::StatusOr<std::unique_ptr<rl::ContextMethod>> MakeConstantFeature(
    const MethodConfig& /*config*/, const rl::MethodEnvironment& /*environment*/,
    const std::string& paper_name) {
  return std::make_unique<ConstantFeatureMethod>(paper_name);
}

// not in the paper: table_column 0
const MethodRegistration kConstantFeature("constant_feature", "Constant feature",
                                          /*table_column=*/0, &MakeConstantFeature);

RunConfig ToyConfig() {
  RunConfig config;
  config.set_name("constant_feature");
  return config;
}

TEST(ToyMethodTest, TheRegistryFindsItByNameUnderItsPaperName) {
  ASSERT_OK_AND_ASSIGN(std::string paper_name, PaperName("constant_feature"));
  EXPECT_EQ(paper_name, "Constant feature");
  ASSERT_OK_AND_ASSIGN(rl::MethodFactory make, MakeMethodFactory("constant_feature", MethodConfig()));
  rl::MethodEnvironment environment;
  environment.env = "di";
  environment.observation_dim = 4;
  environment.action_dim = 2;
  environment.context = *envs::ContextRanges("di");
  environment.sac.add_hidden_sizes(16);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<rl::ContextMethod> method, make(environment));
  EXPECT_EQ(method->name(), "Constant feature");
  EXPECT_EQ(method->spec().feature_dim, 1);
}

// The position of `name` in `names`, or -1.
int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

TEST(ToyMethodTest, ItIsListedAfterThePapersContextMethodsAndBeforeTheAgents) {
  // not in the paper: after its last context method; a context method: before the agents
  const std::vector<std::string> methods = KnownMethods();
  EXPECT_GT(IndexOf(methods, "constant_feature"), IndexOf(methods, "dma_star_sh"));
  const std::vector<std::string> agents = KnownAgents();
  EXPECT_GT(IndexOf(agents, "constant_feature"), IndexOf(agents, "dma_star_sh"));
  EXPECT_LT(IndexOf(agents, "constant_feature"), IndexOf(agents, "amago"));
  // what --method's help and the unknown-name errors list
  EXPECT_THAT(KnownAgentsList(), HasSubstr(", constant_feature, "));
  EXPECT_THAT(PaperName("constant_featur").status(),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("unknown method 'constant_featur'; known: dr, concat, da, dma, "
                                 "dma_pearl, dma_star, dma_star_sh, ")));
  EXPECT_THAT(std::string(PaperName("constant_featur").status().message()),
              HasSubstr(", constant_feature, "));
}

TEST(ToyMethodTest, ItsPresetIsItsFileInContextualPresetsWhichItLacks) {
  EXPECT_THAT(MethodPreset("constant_feature").status(),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("method 'constant_feature' has no preset: "
                                 "contextual/presets/constant_feature.pbtxt is not built in")));
}

TEST(ToyMethodTest, TheTrainerTrainsItAsAnyMethod) {
  // DI, 4 training contexts, 300 random vector steps then 40 updates, evaluated at 0, 20 and 40
  rl::TrainerOptions options;
  options.env = "di";
  options.schedule.set_num_train_envs(4);
  options.schedule.set_learning_starts(300);
  options.schedule.set_total_steps(40);
  options.evaluation.set_every(20);
  options.evaluation.set_episodes(1);
  options.evaluate_eval_sets = false;
  options.show_progress = false;
  ASSERT_OK_AND_ASSIGN(options.make_agent, MakeAgentFactory(ToyConfig()));
  toy_updates = 0;
  ASSERT_OK_AND_ASSIGN(results::RunResult result, rl::Train(options));
  EXPECT_TRUE(result.complete());
  EXPECT_EQ(result.method(), "Constant feature");
  std::vector<int64_t> steps;
  for (const results::Evaluation& evaluation : result.evaluations()) {
    steps.push_back(evaluation.step());
  }
  EXPECT_THAT(steps, ElementsAre(0, 20, 40));
  EXPECT_EQ(toy_updates, 40);  // one per training vector step
}

}  // namespace
}  // namespace ctxrl::contextual
