#include "rl/amago/amago_agent.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/acting_windows.h"
#include "rl/amago/amago_config.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/replay_buffer.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;
using tensor::Tensor;

constexpr int kObs = 4, kAct = 2, kWindow = 4, kRows = 6;

AmagoConfig Small() {
  AmagoConfig config;
  config.set_window(kWindow);
  config.add_tstep_hidden_sizes(16);
  config.set_tstep_output_dim(16);
  config.set_gru_hidden(16);
  config.set_gru_layers(2);
  config.set_state_dim(16);
  config.add_actor_hidden_sizes(16);
  config.add_critic_hidden_sizes(16);
  config.set_num_bins(32);
  config.set_lr_warmup_steps(2);
  config.set_learning_rate(1e-3);
  return config;
}

AgentEnvironment Environment(double lo = -1.0, double hi = 1.0) {
  AgentEnvironment environment;
  environment.env = "di";
  environment.observation_dim = kObs;
  environment.action_dim = kAct;
  environment.action_minimum.assign(kAct, lo);
  environment.action_maximum.assign(kAct, hi);
  environment.seed = 3;
  return environment;
}

// A replay-shaped batch: random transitions, rows of which some start an episode inside.
TransitionBatch Batch(Rng& rng, double lo = -1.0, double hi = 1.0) {
  TransitionBatch b;
  b.observations = tensor::RandomNormal<float>({kRows, kObs}, rng);
  b.actions = tensor::RandomUniform<float>({kRows, kAct}, rng, lo, hi);
  b.rewards = tensor::RandomUniform<float>({kRows, 1}, rng, 0, 1);
  b.next_observations = tensor::RandomNormal<float>({kRows, kObs}, rng);
  b.discounts = Tensor::Full({kRows, 1}, 1.0f);
  b.discounts[0] = 0.0f;
  b.firsts = Tensor::Zeros({kRows, 1});
  b.firsts[1] = 1.0f;
  b.window_observations = tensor::RandomNormal<float>({kRows, kWindow, kObs}, rng);
  b.window_actions = tensor::RandomUniform<float>({kRows, kWindow, kAct}, rng, lo, hi);
  b.window_rewards = tensor::RandomUniform<float>({kRows, kWindow, 1}, rng, 0, 1);
  b.window_next_observations = tensor::RandomNormal<float>({kRows, kWindow, kObs}, rng);
  b.window_firsts = Tensor::Zeros({kRows, kWindow, 1});
  b.window_firsts[2 * kWindow + 0] = 1.0f;
  b.window_firsts[3 * kWindow + 2] = 1.0f;
  b.context_indices.assign(kRows, 0);
  return b;
}

std::vector<float> Values(const nn::ParameterSet& set) {
  std::vector<float> values;
  for (const auto& entry : set.entries()) {
    const Tensor& t = entry.var.value();
    values.insert(values.end(), t.data(), t.data() + t.size());
  }
  return values;
}

TEST(AmagoAgentTest, CreateRejectsBadConfigsNamingTheField) {
  AmagoConfig config = Small();
  config.set_num_critics_td(9);
  EXPECT_THAT(
      AmagoAgent::Create(config, Environment()).status(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("AmagoConfig.num_critics_td = 9; expected in [1, num_critics = 4]")));
  config = Small();
  config.set_window(-3);
  EXPECT_THAT(AmagoAgent::Create(config, Environment()).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("AmagoConfig.window = -3")));
  AgentEnvironment environment = Environment();
  environment.action_maximum.pop_back();
  EXPECT_THAT(AmagoAgent::Create(Small(), environment).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("action bounds")));
}

TEST(AmagoAgentTest, ActsWithinTheBoundsDeterministicallyOrWithExploration) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<AmagoAgent> agent,
                       AmagoAgent::Create(Small(), Environment(0.0, 2.0)));
  EXPECT_EQ(agent->name(), "Amago");
  EXPECT_EQ(agent->window(), kWindow);
  EXPECT_EQ(agent->num_gammas(), 7);
  Rng rng(1);
  const TransitionBatch inputs = Batch(rng, 0.0, 2.0);
  const Tensor greedy = agent->Act(inputs, /*deterministic=*/true);
  const Tensor again = agent->Act(inputs, true);
  const Tensor explored = agent->Act(inputs, false);
  ASSERT_EQ(greedy.shape(), tensor::Shape({kRows, kAct}));
  bool differs = false;
  for (int64_t i = 0; i < greedy.size(); ++i) {
    EXPECT_EQ(greedy[i], again[i]);
    EXPECT_GE(explored[i], 0.0f);
    EXPECT_LE(explored[i], 2.0f);
    EXPECT_GE(greedy[i], 0.0f);
    EXPECT_LE(greedy[i], 2.0f);
    differs |= greedy[i] != explored[i];
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(agent->exploration().step(), 1);  // only stochastic acting counts
}

TEST(AmagoAgentTest, AnUpdateTrainsTheSharedBackboneAndAveragesTheTargetsFromPreStepWeights) {
  ASSERT_OK_AND_ASSIGN(std::unique_ptr<AmagoAgent> agent,
                       AmagoAgent::Create(Small(), Environment()));
  Rng rng(2);
  const TransitionBatch batch = Batch(rng);
  const std::vector<float> online = Values(agent->trainable_parameters());
  const std::vector<float> actor = Values(agent->actor_parameters());
  const std::vector<float> target_actor = Values(agent->target_actor_parameters());
  EXPECT_EQ(actor, target_actor);  // hard copy at construction
  ASSERT_OK_AND_ASSIGN(AmagoMetrics metrics, agent->UpdateWithMetrics(batch));
  EXPECT_TRUE(std::isfinite(metrics.loss));
  EXPECT_GT(metrics.critic_loss, 0.0);
  EXPECT_GT(metrics.gradient_norm, 0.0);
  EXPECT_NEAR(metrics.learning_rate, 1e-3 / 2, 1e-12);  // warm-up: (0 + 1) / 2
  // the sampled transitions' own episodes only: row 1's transition starts one (its K window
  // tokens drop), row 3's starts at token 2 (tokens 0 and 1 drop), row 2's at token 0 (none)
  EXPECT_EQ(metrics.valid_transitions, kRows * (kWindow + 1) - kWindow - 2);
  // every trainable part moved, the backbone included
  const std::vector<float> after = Values(agent->trainable_parameters());
  int backbone_moved = 0, i = 0;
  for (const auto& entry : agent->trainable_parameters().entries()) {
    const Tensor& t = entry.var.value();
    bool moved = false;
    for (int64_t k = 0; k < t.size(); ++k, ++i) moved |= after[i] != online[i];
    if (entry.name.rfind("backbone.", 0) == 0 && moved) ++backbone_moved;
    EXPECT_TRUE(moved) << entry.name;
  }
  EXPECT_GT(backbone_moved, 0);
  // target <- tau * online_before_step + (1 - tau) * target
  const std::vector<float> target_after = Values(agent->target_actor_parameters());
  for (size_t k = 0; k < actor.size(); ++k) {
    EXPECT_NEAR(target_after[k], 0.003f * actor[k] + 0.997f * target_actor[k], 1e-6);
  }
}

TEST(AmagoAgentTest, CompiledUpdatesEqualEagerOnes) {
  for (bool amago1 : {false, true}) {
    AmagoConfig config = Small();
    if (amago1) {
      config.set_critic_kind(CRITIC_KIND_SCALAR_POPART);
      config.set_subset_reduction(SUBSET_REDUCTION_MIN);
      config.set_online_coeff(1.0);
      config.set_offline_coeff(0.1);
      config.set_num_actions_for_value(1);
    }
    AmagoConfig eager_config = config;
    eager_config.set_compiled(false);
    AmagoAgent compiled(config, Environment()), eager(eager_config, Environment());
    Rng rng(4);
    for (int update = 0; update < 3; ++update) {
      const TransitionBatch batch = Batch(rng);
      ASSERT_OK_AND_ASSIGN(AmagoMetrics c, compiled.UpdateWithMetrics(batch));
      ASSERT_OK_AND_ASSIGN(AmagoMetrics e, eager.UpdateWithMetrics(batch));
      ASSERT_EQ(c.loss, e.loss) << update << " amago1 " << amago1;
      if (amago1) {
        EXPECT_NE(c.dpg_loss, 0.0);
      }
      ASSERT_EQ(Values(compiled.checkpoint_parameters()), Values(eager.checkpoint_parameters()))
          << update;
      const Tensor a = compiled.Act(batch, true), b = eager.Act(batch, true);
      for (int64_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]);
    }
  }
}

TEST(AmagoAgentTest, FeedForwardPresetTrains) {
  AmagoConfig config = Small();
  config.set_traj_encoder(TRAJ_ENCODER_FF);
  config.set_ff_hidden(32);
  AmagoAgent agent(config, Environment());
  Rng rng(5);
  for (int update = 0; update < 3; ++update) ASSERT_OK(agent.Update(Batch(rng)));
  EXPECT_EQ(agent.updates(), 3);
}

TEST(AmagoAgentTest, CheckpointsRoundTripEveryNetworkAndStatistic) {
  const std::string path = ::testing::TempDir() + "/amago.checkpoint";
  AmagoAgent trained(Small(), Environment());
  Rng rng(6);
  for (int update = 0; update < 2; ++update) ASSERT_OK(trained.Update(Batch(rng)));
  ASSERT_OK(trained.SaveCheckpoint(path));
  AmagoAgent restored(Small(), Environment());
  EXPECT_NE(Values(restored.checkpoint_parameters()), Values(trained.checkpoint_parameters()));
  ASSERT_OK(restored.LoadCheckpoint(path));
  EXPECT_EQ(Values(restored.checkpoint_parameters()), Values(trained.checkpoint_parameters()));
  EXPECT_EQ(restored.input_norm().mean()[0], trained.input_norm().mean()[0]);
  const TransitionBatch inputs = Batch(rng);
  const Tensor a = restored.Act(inputs, true), b = trained.Act(inputs, true);
  for (int64_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
  // streams, counters and the exploration schedule too: both continue identically
  EXPECT_EQ(restored.updates(), trained.updates());
  const Tensor c = restored.Act(inputs, false), d = trained.Act(inputs, false);
  EXPECT_EQ(c.ToVector(), d.ToVector());
  ASSERT_OK(trained.Update(inputs));
  ASSERT_OK(restored.Update(inputs));
  EXPECT_EQ(Values(restored.checkpoint_parameters()), Values(trained.checkpoint_parameters()));
}

}  // namespace
}  // namespace ctxrl::rl::amago
