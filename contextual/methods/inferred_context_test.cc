#include "contextual/methods/inferred_context.h"

#include <memory>
#include <string>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/adapter.h"
#include "tensor/random.h"

namespace ctxrl::contextual {
namespace {

using autodiff::Var;
using ::ctxrl::testing::StatusIs;
using tensor::Tensor;
using ::testing::HasSubstr;

constexpr int kObs = 4, kAct = 2;

rl::MethodEnvironment Di(int width = 32) {
  rl::MethodEnvironment environment;
  environment.env = "di";
  environment.observation_dim = kObs;
  environment.action_dim = kAct;
  environment.sac.add_hidden_sizes(width);
  environment.seed = 5;
  return environment;
}

MethodConfig Small(ContextUse use) {
  MethodConfig config;
  config.set_context_use(use);
  config.mutable_dynamics()->add_hidden_sizes(32);
  config.mutable_adapter()->set_bottleneck(4);
  return config;
}

rl::TransitionBatch Batch(int64_t b, int window, Rng& rng) {
  rl::TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.actions = tensor::RandomUniform<float>({b, kAct}, rng, -1, 1);
  batch.rewards = Tensor::Zeros({b, 1});
  batch.next_observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.discounts = Tensor::Full({b, 1}, 1.0f);
  batch.window_observations = tensor::RandomNormal<float>({b, window, kObs}, rng);
  batch.window_actions = tensor::RandomUniform<float>({b, window, kAct}, rng, -1, 1);
  batch.window_rewards = Tensor::Zeros({b, window, 1});
  batch.window_next_observations = tensor::RandomNormal<float>({b, window, kObs}, rng);
  return batch;
}

TEST(InferredContextTest, ZReadsTheWindowBeforeARowAndNeverTheRowsOwnTransition) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<InferredContextMethod> method,
                       InferredContextMethod::Create(Small(CONTEXT_USE_CONCAT), Di(), "DMA*"));
  EXPECT_EQ(method->spec().window, 24);  // DI's K
  EXPECT_EQ(method->spec().feature_dim, 8);
  Rng rng(1);
  rl::TransitionBatch batch = Batch(6, 24, rng);
  const std::vector<float> z = method->Representation(batch).ToVector();
  // the transition being learned from (s_t, a_t, s_t+1) changes: z does not
  batch.observations = tensor::RandomNormal<float>({6, kObs}, rng);
  batch.actions = tensor::RandomUniform<float>({6, kAct}, rng, -1, 1);
  batch.next_observations = tensor::RandomNormal<float>({6, kObs}, rng);
  EXPECT_EQ(method->Representation(batch).ToVector(), z);
  // a window token the evaluation subset reads (the last, K - 1) changes: z does
  batch.window_actions[(0 * 24 + 23) * kAct] += 1.0f;
  EXPECT_NE(method->Representation(batch).ToVector(), z);
}

TEST(InferredContextTest, SharedConsumersReceiveTheDynamicsModelsWeightsForTheSameZ) {
  ASSERT_OK_AND_ASSIGN(
      std::unique_ptr<InferredContextMethod> method,
      InferredContextMethod::Create(Small(CONTEXT_USE_SHARED_HYPERNETWORK), Di(), "DMA*-SH"));
  EXPECT_TRUE(method->spec().adapter);
  EXPECT_EQ(method->spec().feature_dim, 0);  // z is not concatenated
  Rng rng(2);
  const rl::TransitionBatch batch = Batch(5, 24, rng);
  // evaluation conditioning: the hypernetwork's formed weights for the evaluation z
  const std::vector<Tensor> weights = method->ConditioningInputs(batch, /*training=*/false);
  const Tensor z = method->Representation(batch);
  const nn::GeneratedWeights<float> formed =
      method->dynamics().hypernetwork().Forward(Var::Constant(z));
  ASSERT_EQ(weights.size(), 4u);
  for (size_t i : {0, 1, 3}) {
    EXPECT_EQ(weights[i].ToVector(), formed.tensors[i].value().ToVector()) << formed.names[i];
  }
  // W2 stored transposed for the readers (nn/adapter.h); the same products up to rounding
  const Tensor w2 = formed.Get("W2").value();
  const int64_t f = w2.dim(1), k = w2.dim(2);
  ASSERT_EQ(weights[2].shape(), tensor::Shape({w2.dim(0), k, f}));
  for (int64_t b = 0; b < w2.dim(0); ++b) {
    for (int64_t j = 0; j < f; ++j) {
      for (int64_t i = 0; i < k; ++i) {
        const float expected = w2[(b * f + j) * k + i];
        ASSERT_NEAR(weights[2][(b * k + i) * f + j], expected, 1e-6f * (1 + std::abs(expected)))
            << "W2[" << b << ", " << j << ", " << i << "]";
      }
    }
  }
  // and every one of SAC's networks is handed exactly those tensors
  std::vector<Var> inputs;
  for (const Tensor& w : weights) inputs.push_back(Var::Constant(w));
  for (rl::SacNetwork n :
       {rl::SacNetwork::kActor, rl::SacNetwork::kCritic1, rl::SacNetwork::kTargetCritic2}) {
    const rl::Conditioning c = method->Condition(n, inputs);
    const auto& generated = std::get<nn::GeneratedWeights<float>>(c.adapter);
    EXPECT_EQ(generated.names, nn::FormedAdapterNames());
    EXPECT_EQ(generated.Get("W2T").value().ToVector(), weights[2].ToVector());
    EXPECT_FALSE(c.features.defined());
  }
}

TEST(InferredContextTest, ASlowConsumerHypernetworkIsAPolyakCopyOfTheModelsOwn) {
  MethodConfig config = Small(CONTEXT_USE_SHARED_HYPERNETWORK);
  const double tau = 0.25;
  config.mutable_dynamics()->set_consumer_hypernetwork_tau(tau);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<InferredContextMethod> method,
                       InferredContextMethod::Create(config, Di(), "DMA*-SH"));
  const nn::ParameterSet& own = method->dynamics().hypernetwork().parameters();
  const nn::ParameterSet& slow = method->consumer_hypernetwork().parameters();
  ASSERT_NE(&own, &slow);
  ASSERT_EQ(own.size(), slow.size());
  const auto values = [](const nn::ParameterSet& set) {
    std::vector<std::vector<float>> v;
    for (const auto& entry : set.entries()) v.push_back(entry.var.value().ToVector());
    return v;
  };
  EXPECT_EQ(values(slow), values(own));  // a copy at construction
  // checkpointed with the method, trained by no loss
  EXPECT_EQ(method->OwnParameters().size(),
            method->encoder().parameters().size() + method->dynamics().parameters().size() +
                slow.size());
  Rng rng(6);
  const rl::TransitionBatch batch = Batch(8, 24, rng);
  for (const std::string& name : method->OwnLossReach(batch)) {
    EXPECT_EQ(name.rfind("consumer_hypernetwork.", 0), std::string::npos) << name;
  }
  const auto own_before = values(own), slow_before = values(slow);
  ASSERT_OK(method->Update(batch).status());
  // what acting reads before the step
  const std::vector<Tensor> formed_slow = method->ConditioningInputs(batch, /*training=*/false);
  method->ApplyUpdate();
  const auto own_after = values(own), slow_after = values(slow);
  ASSERT_NE(own_after, own_before);
  for (size_t p = 0; p < slow_after.size(); ++p) {
    for (size_t i = 0; i < slow_after[p].size(); ++i) {
      ASSERT_NEAR(slow_after[p][i], tau * own_after[p][i] + (1 - tau) * slow_before[p][i], 1e-6)
          << slow.entries()[p].name << "[" << i << "]";
    }
  }
  // acting reads the slow copy: its weights for the evaluation z
  const Tensor z = method->Representation(batch);
  const nn::GeneratedWeights<float> expected =
      method->consumer_hypernetwork().Forward(Var::Constant(z));
  const std::vector<Tensor> weights = method->ConditioningInputs(batch, /*training=*/false);
  EXPECT_EQ(weights[0].ToVector(), expected.Get("W1").value().ToVector());
  const nn::GeneratedWeights<float> own_weights =
      method->dynamics().hypernetwork().Forward(Var::Constant(z));
  EXPECT_NE(weights[0].ToVector(), own_weights.Get("W1").value().ToVector());
  EXPECT_NE(weights[0].ToVector(), formed_slow[0].ToVector());  // the copy moved
}

TEST(InferredContextTest, AnUpdateTrainsTheModelAndHandsTheRlStepsItsOwnZ) {
  MethodConfig config = Small(CONTEXT_USE_CONCAT);
  config.mutable_encoder()->set_mask_rate(0);
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<InferredContextMethod> method,
                       InferredContextMethod::Create(config, Di(), "DMA"));
  Rng rng(3);
  rl::TransitionBatch batch = Batch(32, 24, rng);
  // dynamics a model can fit: s' = s + (a0, a1, -a0, -a1) / 2
  for (int64_t i = 0; i < 32; ++i) {
    for (int64_t j = 0; j < kObs; ++j) {
      const float a = batch.actions.at(i, j % kAct);
      batch.next_observations.at(i, j) =
          batch.observations.at(i, j) + (j < kAct ? 0.5f : -0.5f) * a;
    }
  }
  double first = 0, last = 0;
  for (int i = 0; i < 200; ++i) {
    ASSERT_OK_AND_ASSIGN(rl::MethodUpdate update, method->Update(batch));
    ASSERT_TRUE(update.step_pending);
    method->ApplyUpdate();
    ASSERT_EQ(update.conditioning_inputs.size(), 1u);
    EXPECT_EQ(update.conditioning_inputs[0].shape(), tensor::Shape({32, 8}));
    if (i == 0) first = update.loss;
    last = update.loss;
  }
  EXPECT_LT(last, 0.35 * first);  // the dynamics model fits the batch (measured: 0.25)
}

TEST(InferredContextTest, AWindowSubsetWithoutTokensOrAModelNarrowerThanSacIsRefused) {
  MethodConfig config = Small(CONTEXT_USE_CONCAT);
  config.mutable_encoder()->set_window(4);
  config.mutable_encoder()->set_subset_fraction(0.2);  // int(0.8) = 0 tokens
  EXPECT_THAT(InferredContextMethod::Create(config, Di(), "DMA").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("keeps int(0.2 · 4) = 0 tokens of the window K = 4")));
  EXPECT_THAT(InferredContextMethod::Create(Small(CONTEXT_USE_SHARED_HYPERNETWORK),
                                            Di(/*width=*/64), "DMA*-SH")
                  .status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("MethodConfig.dynamics.hidden_sizes ends in 32; expected "
                                 "SacConfig.hidden_sizes' 64")));
}

TEST(InferredContextTest, ANonFiniteDynamicsLossIsAnErrorNamingIt) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<InferredContextMethod> method,
                       InferredContextMethod::Create(Small(CONTEXT_USE_CONCAT), Di(), "DMA*"));
  Rng rng(4);
  rl::TransitionBatch batch = Batch(8, 24, rng);
  batch.next_observations[3] = std::nanf("");
  EXPECT_THAT(method->Update(batch).status(),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("dynamics loss is nan at update 0")));
}

}  // namespace
}  // namespace ctxrl::contextual
