#include "contextual/methods/decision_adapter.h"

#include <memory>
#include <set>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "gtest/gtest.h"
#include "nn/adapted_mlp.h"
#include "tensor/random.h"

namespace ctxrl::contextual {
namespace {

rl::MethodEnvironment Di(int width) {
  rl::MethodEnvironment environment;
  environment.env = "di";
  environment.context = *envs::ContextRanges("di");
  environment.sac.add_hidden_sizes(width);
  environment.seed = 3;
  return environment;
}

TEST(DecisionAdapterTest, RowsSharingAContextGetTheWeightsEachRowWouldGetAlone) {
  MethodConfig config;
  config.mutable_adapter()->set_bottleneck(4);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<DecisionAdapterMethod> da,
                       DecisionAdapterMethod::Create(config, Di(16)));
  // 3 blocks of 4 rows (a stratified replay batch) and the same rows in a mixed order
  rl::TransitionBatch blocks, mixed;
  blocks.contexts = tensor::Tensor::Empty({12, 2});
  mixed.contexts = tensor::Tensor::Empty({12, 2});
  for (int i = 0; i < 12; ++i) {
    const int c = i / 4, m = (i * 5) % 12 / 4;  // m: a permutation of the blocks' rows
    blocks.contexts.at(i, 0) = 0.6f + 0.2f * static_cast<float>(c);
    blocks.contexts.at(i, 1) = c == 1 ? 1.0f : -1.0f;
    mixed.contexts.at(i, 0) = 0.6f + 0.2f * static_cast<float>(m);
    mixed.contexts.at(i, 1) = m == 1 ? 1.0f : -1.0f;
  }
  const tensor::Tensor grouped = da->ConditioningInputs(blocks, true)[0];
  EXPECT_EQ(grouped.shape(), tensor::Shape({3, 2}));  // 3 sets of weights generated, not 12
  EXPECT_EQ(da->ConditioningInputs(mixed, true)[0].shape(), tensor::Shape({12, 2}));

  // the actor's trunk with its adapter: the grouped weights act on each row as that row's own
  Rng rng(4);
  const nn::AdaptedMlp actor(/*input=*/3, {16}, {{"mean", 2}}, /*adapter_slot=*/true, rng);
  const autodiff::Var x = autodiff::Var::Constant(tensor::RandomNormal<float>({12, 3}, rng));
  const tensor::Tensor together =
      actor.Forward(x, da->Condition(rl::SacNetwork::kActor, {autodiff::Var::Constant(grouped)})
                           .adapter)[0]
          .value();
  for (int i = 0; i < 12; ++i) {
    rl::TransitionBatch one;
    one.contexts = tensor::Tensor::FromVector({1, 2}, {blocks.contexts.at(i, 0),
                                                       blocks.contexts.at(i, 1)});
    const tensor::Tensor alone_context = da->ConditioningInputs(one, false)[0];
    ASSERT_EQ(alone_context.shape(), tensor::Shape({1, 2}));
    const autodiff::Var row = autodiff::Var::Constant(
        tensor::Tensor::FromVector({1, 3}, {x.value().at(i, 0), x.value().at(i, 1),
                                            x.value().at(i, 2)}));
    const tensor::Tensor alone =
        actor.Forward(row, da->Condition(rl::SacNetwork::kActor,
                                         {autodiff::Var::Constant(alone_context)})
                               .adapter)[0]
            .value();
    EXPECT_NEAR(together.at(i, 0), alone[0], 1e-5) << i;
    EXPECT_NEAR(together.at(i, 1), alone[1], 1e-5) << i;
  }
}

TEST(DecisionAdapterTest, EachNetworkOwnsAHypernetworkTrainedByItsLoss) {
  MethodConfig config;
  config.mutable_adapter()->set_bottleneck(4);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<DecisionAdapterMethod> da,
                       DecisionAdapterMethod::Create(config, Di(16)));
  EXPECT_TRUE(da->spec().adapter);
  EXPECT_EQ(da->spec().feature_dim, 0);
  // five distinct hypernetworks (the targets become copies in SAC), none owned outside RL
  std::set<const autodiff::Node<float>*> first_weights;
  for (rl::SacNetwork n : {rl::SacNetwork::kActor, rl::SacNetwork::kCritic1,
                           rl::SacNetwork::kCritic2, rl::SacNetwork::kTargetCritic1,
                           rl::SacNetwork::kTargetCritic2}) {
    ASSERT_GT(da->RlParameters(n).size(), 0);
    first_weights.insert(da->RlParameters(n).entries()[0].var.node());
  }
  EXPECT_EQ(first_weights.size(), 5u);
  EXPECT_EQ(da->OwnParameters().size(), 0);
}

}  // namespace
}  // namespace ctxrl::contextual
