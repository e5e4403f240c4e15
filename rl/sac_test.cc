#include "rl/sac.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/replay_buffer.h"
#include "rl/sac_config.h"
#include "tensor/random.h"

namespace ctxrl::rl {
namespace {

using autodiff::Var;
using ::ctxrl::testing::StatusIs;
using tensor::Tensor;
using ::testing::HasSubstr;

SacConfig SmallConfig() {
  SacConfig config;
  config.add_hidden_sizes(32);
  config.add_hidden_sizes(32);
  return config;
}

SacDimensions Dims(int obs, int act, double lo = -1, double hi = 1) {
  SacDimensions dims;
  dims.observation_dim = obs;
  dims.action_dim = act;
  dims.action_minimum.assign(act, lo);
  dims.action_maximum.assign(act, hi);
  return dims;
}

TransitionBatch RandomBatch(int64_t b, int obs, int act, Rng& rng) {
  TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, obs}, rng);
  batch.actions = tensor::RandomUniform<float>({b, act}, rng, -1, 1);
  batch.rewards = tensor::RandomUniform<float>({b, 1}, rng, 0, 1);
  batch.next_observations = tensor::RandomNormal<float>({b, obs}, rng);
  batch.discounts = Tensor::Full({b, 1}, 1.0f);
  batch.context_indices.assign(b, 0);
  return batch;
}

// One-step bandit episodes: observation 0, discount 0, rows alternating between contexts 0 and
// 1; actions and rewards are the caller's to fill.
TransitionBatch BanditBatch(int64_t b) {
  TransitionBatch batch;
  batch.observations = Tensor::Zeros({b, 1});
  batch.next_observations = Tensor::Zeros({b, 1});
  batch.discounts = Tensor::Zeros({b, 1});
  batch.rewards = Tensor::Empty({b, 1});
  batch.context_indices.resize(static_cast<size_t>(b));
  for (int64_t i = 0; i < b; ++i) batch.context_indices[i] = static_cast<int>(i % 2);
  return batch;
}

// Sets the output layer of both target critics to the constant functions `c1` and `c2`.
void SetTargetCriticsConstant(const SacLearner& learner, float c1, float c2) {
  for (const auto& entry : learner.target_critic_parameters().entries()) {
    const bool output_layer = entry.name.find(".q.") != std::string::npos;  // the "q" head
    if (!output_layer) continue;
    const bool is_bias = entry.name.find("bias") != std::string::npos;
    const float c = entry.name.rfind("q1", 0) == 0 ? c1 : c2;
    entry.var.value().Fill(is_bias ? c : 0.0f);
  }
}

TEST(SacTest, TdTargetStopsAtTerminalStatesAndBootstrapsThroughTruncation) {
  SacConfig config = SmallConfig();
  config.set_autotune_alpha(false);
  config.set_fixed_alpha(1e-12);  // makes the entropy term vanish
  SacLearner learner(config, Dims(3, 2), nullptr, /*seed=*/1);
  SetTargetCriticsConstant(learner, 5.0f, 7.0f);  // min_j Q'_j = 5 everywhere
  Rng rng(2);
  TransitionBatch batch = RandomBatch(4, 3, 2, rng);
  // rows 0, 2: terminated (discount 0); rows 1, 3: mid-episode or truncated (discount 1)
  const float rewards[] = {1, 2, 3, 4}, discounts[] = {0, 1, 0, 1};
  for (int i = 0; i < 4; ++i) {
    batch.rewards[i] = rewards[i];
    batch.discounts[i] = discounts[i];
  }
  const Tensor y = learner.TdTarget(batch);
  EXPECT_NEAR(y[0], 1.0, 1e-5);
  EXPECT_NEAR(y[1], 2.0 + 0.99 * 5.0, 1e-4);
  EXPECT_NEAR(y[2], 3.0, 1e-5);
  EXPECT_NEAR(y[3], 4.0 + 0.99 * 5.0, 1e-4);
}

TEST(SacTest, TdTargetEntropyTermScalesWithAlphaAndVanishesAtTerminalStates) {
  // Two learners with the same seed draw the same a' and log pi(a'|s'); with Q' = 0 and r = 0,
  // y = -gamma * discount * alpha * log pi, so doubling alpha doubles y where discount = 1.
  TransitionBatch batch;
  {
    Rng rng(3);
    batch = RandomBatch(64, 3, 1, rng);
  }
  for (int i = 0; i < 64; ++i) {
    batch.rewards[i] = 0.0f;
    batch.discounts[i] = float(i % 2);
  }
  std::vector<Tensor> targets;
  for (double alpha : {0.5, 1.0}) {
    SacConfig config = SmallConfig();
    config.set_autotune_alpha(false);
    config.set_fixed_alpha(alpha);
    SacLearner learner(config, Dims(3, 1), nullptr, 1);
    SetTargetCriticsConstant(learner, 0.0f, 0.0f);
    targets.push_back(learner.TdTarget(batch));
  }
  int nonzero = 0;
  for (int i = 0; i < 64; ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(targets[0][i], 0.0f);
      EXPECT_EQ(targets[1][i], 0.0f);
    } else {
      EXPECT_NEAR(targets[1][i], 2.0f * targets[0][i], 1e-5);
      nonzero += targets[0][i] != 0.0f;
    }
  }
  EXPECT_EQ(nonzero, 32);
}

TEST(SacTest, TemperatureGrowsWhenEntropyIsBelowTargetAndShrinksAbove) {
  Rng rng(4);
  const TransitionBatch batch = RandomBatch(64, 3, 2, rng);
  // the entropy of a tanh-squashed density on (-1, 1)^2 is at most 2 log 2 < 5
  SacConfig high = SmallConfig();
  high.set_target_entropy(5.0);
  SacLearner grows(high, Dims(3, 2), nullptr, 5);
  SacConfig low = SmallConfig();
  low.set_target_entropy(-50.0);
  SacLearner shrinks(low, Dims(3, 2), nullptr, 5);
  ASSERT_EQ(grows.alpha(), 1.0);
  for (int i = 0; i < 4; ++i) {
    ASSERT_OK(grows.Update(batch).status());
    ASSERT_OK(shrinks.Update(batch).status());
  }
  EXPECT_GT(grows.alpha(), 1.0);
  EXPECT_LT(shrinks.alpha(), 1.0);
  // Adam's first steps move log alpha by ~lr each: 4 updates with 2 steps on even updates
  EXPECT_NEAR(std::log(grows.alpha()), 4 * 3e-4, 1e-4);
}

TEST(SacTest, PolyakMovesTargetsTauOfTheWayToTheOnlineCritics) {
  SacConfig config = SmallConfig();
  config.set_tau(0.1);
  SacLearner learner(config, Dims(3, 2), nullptr, 6);
  const auto& online = learner.critic_parameters().entries();
  const auto& target = learner.target_critic_parameters().entries();
  ASSERT_EQ(online.size(), target.size());
  std::vector<std::vector<float>> before;
  for (size_t i = 0; i < target.size(); ++i) {
    EXPECT_EQ(target[i].var.value().ToVector(), online[i].var.value().ToVector());  // copies
    before.push_back(target[i].var.value().ToVector());
  }
  Rng rng(7);
  ASSERT_OK(learner.Update(RandomBatch(32, 3, 2, rng)).status());
  for (size_t i = 0; i < target.size(); ++i) {
    const std::vector<float> now = target[i].var.value().ToVector();
    const std::vector<float> q = online[i].var.value().ToVector();
    bool moved = false;
    for (size_t j = 0; j < now.size(); ++j) {
      EXPECT_NEAR(now[j], 0.1 * q[j] + 0.9 * before[i][j], 1e-6) << target[i].name;
      moved = moved || now[j] != before[i][j];
    }
    EXPECT_TRUE(moved) << target[i].name;
  }
}

TEST(SacTest, SameSeedGivesIdenticalUpdates) {
  SacLearner a(SmallConfig(), Dims(4, 2), nullptr, 11), b(SmallConfig(), Dims(4, 2), nullptr, 11);
  SacLearner other(SmallConfig(), Dims(4, 2), nullptr, 12);
  Rng rng(8);
  std::vector<TransitionBatch> batches;
  for (int i = 0; i < 4; ++i) batches.push_back(RandomBatch(48, 4, 2, rng));
  double other_loss = 0, a_loss = 0;
  for (const TransitionBatch& batch : batches) {
    ASSERT_OK_AND_ASSIGN(SacMetrics ma, a.Update(batch));
    ASSERT_OK_AND_ASSIGN(SacMetrics mb, b.Update(batch));
    ASSERT_OK_AND_ASSIGN(SacMetrics mo, other.Update(batch));
    EXPECT_EQ(ma.critic_loss, mb.critic_loss);
    EXPECT_EQ(ma.actor_loss, mb.actor_loss);
    EXPECT_EQ(ma.alpha, mb.alpha);
    a_loss += ma.critic_loss;
    other_loss += mo.critic_loss;
  }
  EXPECT_NE(a_loss, other_loss);
  for (int i = 0; i < a.actor_parameters().size(); ++i) {
    EXPECT_EQ(a.actor_parameters().entries()[i].var.value().ToVector(),
              b.actor_parameters().entries()[i].var.value().ToVector());
  }
  TransitionBatch obs = RandomBatch(5, 4, 2, rng);
  EXPECT_EQ(a.Act(obs, false).ToVector(), b.Act(obs, false).ToVector());
}

// every parameter of a learner, in checkpoint order
std::vector<std::vector<float>> AllParameters(const SacLearner& learner) {
  std::vector<std::vector<float>> values;
  for (const nn::ParameterSet* set : {&learner.actor_parameters(), &learner.critic_parameters(),
                                      &learner.target_critic_parameters()}) {
    for (const auto& entry : set->entries()) values.push_back(entry.var.value().ToVector());
  }
  values.push_back(learner.log_alpha().value().ToVector());
  return values;
}

TEST(SacTest, CheckpointRestoresEveryNetworkAndRejectsOtherShapes) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/sac.checkpoint";
  SacLearner trained(SmallConfig(), Dims(4, 2), nullptr, 5);
  Rng rng(6);
  for (int i = 0; i < 3; ++i) ASSERT_OK(trained.Update(RandomBatch(32, 4, 2, rng)).status());
  ASSERT_OK(trained.SaveCheckpoint(path));

  SacLearner restored(SmallConfig(), Dims(4, 2), nullptr, 99);
  ASSERT_NE(AllParameters(restored), AllParameters(trained));
  ASSERT_OK(restored.LoadCheckpoint(path));
  EXPECT_EQ(AllParameters(restored), AllParameters(trained));
  EXPECT_EQ(restored.alpha(), trained.alpha());
  EXPECT_EQ(restored.updates(), trained.updates());
  // the noise streams too: both continue with the same draws
  const TransitionBatch next = RandomBatch(32, 4, 2, rng);
  ASSERT_OK(trained.Update(next).status());
  ASSERT_OK(restored.Update(next).status());
  EXPECT_EQ(AllParameters(restored), AllParameters(trained));
  EXPECT_EQ(restored.Act(next, false).ToVector(), trained.Act(next, false).ToVector());

  // another observation size: refused, nothing changed
  SacLearner other(SmallConfig(), Dims(5, 2), nullptr, 7);
  const auto before = AllParameters(other);
  EXPECT_THAT(other.LoadCheckpoint(path),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("actor.trunk")));
  EXPECT_EQ(AllParameters(other), before);
}

TEST(SacTest, NonFiniteLossIsAnInternalErrorNamingLossAndUpdate) {
  SacLearner learner(SmallConfig(), Dims(3, 2), nullptr, 1);
  Rng rng(9);
  ASSERT_OK(learner.Update(RandomBatch(16, 3, 2, rng)).status());
  TransitionBatch bad = RandomBatch(16, 3, 2, rng);
  bad.rewards[3] = std::nanf("");
  EXPECT_THAT(learner.Update(bad).status(),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("critic loss is nan at update 1")));
}

TEST(SacTest, ActionsStayInsideTheBounds) {
  SacLearner learner(SmallConfig(), Dims(3, 2, -2.0, 3.0), nullptr, 1);
  Rng rng(10);
  TransitionBatch inputs = RandomBatch(200, 3, 2, rng);
  inputs.observations.array() *= 50.0f;  // saturate the squash
  for (bool deterministic : {false, true}) {
    const Tensor a = learner.Act(inputs, deterministic);
    ASSERT_EQ(a.dim(0), 200);
    ASSERT_EQ(a.dim(1), 2);
    for (int64_t i = 0; i < a.size(); ++i) {
      EXPECT_GE(a[i], -2.0f);
      EXPECT_LE(a[i], 3.0f);
    }
  }
  EXPECT_EQ(learner.Act(inputs, true).ToVector(), learner.Act(inputs, true).ToVector());
}

// An explicit-context method (as Concat is): the one-hot of each row's context index as
// features of every network.
class OneHotContext : public ContextMethod {
 public:
  std::string name() const override { return "one_hot"; }
  ConditioningSpec spec() const override {
    ConditioningSpec spec;
    spec.feature_dim = 2;
    return spec;
  }
  std::vector<Tensor> ConditioningInputs(const TransitionBatch& batch, bool) override {
    Tensor f = Tensor::Zeros({batch.observations.dim(0), 2});
    for (int64_t i = 0; i < f.dim(0); ++i) f.at(i, batch.context_indices[i]) = 1.0f;
    return {f};
  }
  absl::StatusOr<MethodUpdate> Update(const TransitionBatch& batch) override {
    ++updates;
    return MethodUpdate{0.0, ConditioningInputs(batch, true)};
  }
  Conditioning Condition(SacNetwork, absl::Span<const Var> inputs) const override {
    return {inputs[0], {}};
  }
  int updates = 0;
};

TEST(SacTest, ContextFeaturesReachActorAndCritics) {
  // a bandit whose best action is +0.5 in context 0 and -0.5 in context 1: only a policy that
  // sees the features can get both right. Each batch draws its rows' contexts anew, so a
  // learner that read an earlier batch's features would learn nothing.
  OneHotContext context;
  SacConfig config = SmallConfig();
  config.set_critic_learning_rate(1e-3);
  config.set_autotune_alpha(false);
  config.set_fixed_alpha(0.01);
  SacLearner learner(config, Dims(1, 1), &context, 3);
  Rng rng(12);
  const int64_t b = 64;
  TransitionBatch batch = BanditBatch(b);
  for (int step = 0; step < 1500; ++step) {
    batch.actions = tensor::RandomUniform<float>({b, 1}, rng, -1, 1);
    for (int64_t i = 0; i < b; ++i) {
      batch.context_indices[i] = static_cast<int>(rng.UniformInt(2));
      const float best = batch.context_indices[i] == 0 ? 0.5f : -0.5f;
      batch.rewards[i] = -std::pow(batch.actions[i] - best, 2.0f);
    }
    ASSERT_OK(learner.Update(batch).status());
  }
  EXPECT_EQ(context.updates, 1500);  // the method's own step runs once per update
  TransitionBatch query;
  query.observations = Tensor::Zeros({2, 1});
  query.context_indices = {0, 1};
  const Tensor a = learner.Act(query, true);
  EXPECT_NEAR(a[0], 0.5, 0.15);
  EXPECT_NEAR(a[1], -0.5, 0.15);
}

TEST(SacTest, CompiledUpdatesAreBitIdenticalToEagerOnes) {
  // the full update (critic, two actor and two temperature steps, Polyak) with context
  // features and action bounds other than [-1, 1]; 6 updates on changing batches
  OneHotContext eager_context, compiled_context;
  SacLearner eager(SmallConfig(), Dims(3, 2, -2, 3), &eager_context, 21,
                   /*compiled_updates=*/false);
  SacLearner compiled(SmallConfig(), Dims(3, 2, -2, 3), &compiled_context, 21,
                      /*compiled_updates=*/true);
  Rng rng(22);
  for (int update = 0; update < 6; ++update) {
    // 40 rows: the compiled losses fuse their elementwise chains in blocks of 16, 16 and 8
    TransitionBatch batch = RandomBatch(40, 3, 2, rng);
    for (int64_t i = 0; i < 40; ++i) batch.context_indices[i] = static_cast<int>(i % 2);
    batch.discounts[5] = 0.0f;
    ASSERT_OK_AND_ASSIGN(SacMetrics e, eager.Update(batch));
    ASSERT_OK_AND_ASSIGN(SacMetrics c, compiled.Update(batch));
    ASSERT_EQ(e.critic_loss, c.critic_loss) << update;
    ASSERT_EQ(e.q1, c.q1) << update;
    ASSERT_EQ(e.target, c.target) << update;
    ASSERT_EQ(e.actor_loss, c.actor_loss) << update;
    ASSERT_EQ(e.entropy, c.entropy) << update;
    ASSERT_EQ(e.alpha, c.alpha) << update;
    ASSERT_EQ(AllParameters(eager), AllParameters(compiled)) << update;
  }
  EXPECT_NE(eager.alpha(), 1.0);  // the temperature moved, and identically
}

TEST(SacTest, LearnsTheBestActionOfAContinuousBandit) {
  // one-step episodes (discount 0), reward -(a - 0.5)^2: the greedy action must approach 0.5
  SacConfig config = SmallConfig();
  config.set_critic_learning_rate(1e-3);
  // a small fixed temperature: the entropy bonus of a tanh-squashed policy pulls towards 0
  config.set_autotune_alpha(false);
  config.set_fixed_alpha(0.01);
  SacLearner learner(config, Dims(1, 1), nullptr, 3);
  Rng rng(11);
  const int64_t b = 64;
  TransitionBatch batch = BanditBatch(b);
  for (int step = 0; step < 1500; ++step) {
    batch.actions = tensor::RandomUniform<float>({b, 1}, rng, -1, 1);
    for (int64_t i = 0; i < b; ++i) batch.rewards[i] = -std::pow(batch.actions[i] - 0.5f, 2.0f);
    ASSERT_OK(learner.Update(batch).status());
  }
  TransitionBatch query;
  query.observations = Tensor::Zeros({1, 1});
  EXPECT_NEAR(learner.Act(query, true)[0], 0.5, 0.1);
}

}  // namespace
}  // namespace ctxrl::rl
