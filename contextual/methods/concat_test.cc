#include "contextual/methods/concat.h"

#include <memory>

#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "gtest/gtest.h"

namespace ctxrl::contextual {
namespace {

TEST(ConcatTest, EveryNetworkGetsEachRowsOwnScaledContext) {
  rl::MethodEnvironment environment;
  environment.env = "cartpole";
  environment.context = *envs::ContextRanges("cartpole");  // length [0.3, 0.85], action factor
  MethodConfig config;
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<ConcatMethod> concat,
                       ConcatMethod::Create(config, environment));
  EXPECT_EQ(concat->spec().feature_dim, 2);
  EXPECT_EQ(concat->spec().window, 0);
  // an eval-out row (length 2.0) and a training row, in either order
  rl::TransitionBatch batch;
  batch.observations = tensor::Tensor::Zeros({2, 5});
  batch.contexts = tensor::Tensor::FromVector({2, 2}, {2.0f, -1.0f, 0.3f, 1.0f});
  const std::vector<tensor::Tensor> inputs = concat->ConditioningInputs(batch, false);
  ASSERT_EQ(inputs.size(), 1u);
  const float length_out = 2.0f * (2.0f - 0.3f) / (0.85f - 0.3f) - 1.0f;
  EXPECT_NEAR(inputs[0].at(0, 0), length_out, 1e-5);
  EXPECT_EQ(inputs[0].at(0, 1), -1.0f);
  EXPECT_NEAR(inputs[0].at(1, 0), -1.0f, 1e-6);
  EXPECT_EQ(inputs[0].at(1, 1), 1.0f);
  const rl::Conditioning c =
      concat->Condition(rl::SacNetwork::kTargetCritic2, {autodiff::Var::Constant(inputs[0])});
  EXPECT_EQ(c.features.value().ToVector(), inputs[0].ToVector());
  EXPECT_TRUE(std::holds_alternative<std::monostate>(c.adapter));
}

}  // namespace
}  // namespace ctxrl::contextual
