// The contract every registered method keeps with SAC (docs/methods.md): each loss trains
// exactly the parameters the paper says, targets are Polyak copies of everything that has a
// target, checkpoints round-trip bit for bit, and compiled updates equal eager ones.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "base/file_io.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "contextual/method_config.pb.h"
#include "contextual/registry.h"
#include "envs/context_sets.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/context_method.h"
#include "rl/replay_buffer.h"
#include "rl/sac.h"
#include "tensor/gemm.h"
#include "tensor/random.h"

namespace ctxrl::contextual {
namespace {

using tensor::Tensor;

constexpr int kObs = 4, kAct = 2, kContexts = 4, kPerContext = 3;

// A small DI-shaped learner with `name`'s preset (networks narrowed for speed).
struct Fixture {
  explicit Fixture(const std::string& name, bool compiled = true, uint64_t seed = 1) {
    RunConfig preset = *MethodPreset(name);
    MethodConfig method = preset.method();
    method.mutable_adapter()->set_bottleneck(4);
    method.mutable_adapter()->clear_hypernetwork_hidden_sizes();
    method.mutable_adapter()->add_hypernetwork_hidden_sizes(8);
    method.mutable_dynamics()->clear_hidden_sizes();
    method.mutable_dynamics()->add_hidden_sizes(16);
    method.mutable_dynamics()->add_hidden_sizes(16);
    config = preset.method().sac();
    config.add_hidden_sizes(16);
    config.add_hidden_sizes(16);
    rl::MethodEnvironment environment;
    environment.env = "di";
    environment.observation_dim = kObs;
    environment.action_dim = kAct;
    environment.context = *envs::ContextRanges("di");
    environment.sac = config;
    environment.seed = seed;
    environment.compiled_updates = compiled;
    context_method = (*MakeMethodFactory(name, method))(environment).value();
    rl::SacDimensions dims;
    dims.observation_dim = kObs;
    dims.action_dim = kAct;
    dims.action_minimum.assign(kAct, -1.0);
    dims.action_maximum.assign(kAct, 1.0);
    learner =
        std::make_unique<rl::SacLearner>(config, dims, context_method.get(), seed, compiled);
  }
  rl::SacConfig config;
  std::unique_ptr<rl::ContextMethod> context_method;
  std::unique_ptr<rl::SacLearner> learner;
};

// A stratified batch: kContexts blocks of kPerContext rows, each block one DI context, with
// windows of `window` random transitions before each row.
rl::TransitionBatch Batch(Rng& rng, int window = 24) {
  const int64_t b = kContexts * kPerContext;
  rl::TransitionBatch batch;
  batch.observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.actions = tensor::RandomUniform<float>({b, kAct}, rng, -1, 1);
  batch.rewards = tensor::RandomUniform<float>({b, 1}, rng, 0, 1);
  batch.next_observations = tensor::RandomNormal<float>({b, kObs}, rng);
  batch.discounts = Tensor::Full({b, 1}, 1.0f);
  batch.contexts = Tensor::Empty({b, 2});
  batch.context_indices.resize(b);
  for (int64_t i = 0; i < b; ++i) {
    const int c = static_cast<int>(i / kPerContext);
    batch.context_indices[i] = c;
    batch.contexts.at(i, 0) = 0.5f + 0.3f * static_cast<float>(c);  // mass
    batch.contexts.at(i, 1) = c % 2 == 0 ? -1.0f : 1.0f;           // action factor
  }
  batch.window_observations = tensor::RandomNormal<float>({b, window, kObs}, rng);
  batch.window_actions = tensor::RandomUniform<float>({b, window, kAct}, rng, -1, 1);
  batch.window_rewards = tensor::RandomUniform<float>({b, window, 1}, rng, 0, 1);
  batch.window_next_observations = tensor::RandomNormal<float>({b, window, kObs}, rng);
  return batch;
}

std::vector<std::string> NamesWithPrefix(const nn::ParameterSet& set, const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& entry : set.entries()) {
    if (absl::StartsWith(entry.name, prefix)) names.push_back(entry.name);
  }
  return names;
}

std::vector<std::vector<float>> Values(const nn::ParameterSet& set) {
  std::vector<std::vector<float>> values;
  for (const auto& entry : set.entries()) values.push_back(entry.var.value().ToVector());
  return values;
}

class MethodContractTest : public ::testing::TestWithParam<std::string> {};

// Shifts critic `name`'s output by `delta` (its "q" head bias), so that it is the minimum of
// the two everywhere: the actor loss then differentiates through that critic alone.
void ShiftCritic(const rl::SacLearner& learner, const std::string& name, float delta) {
  for (const auto& entry : learner.critic_parameters().entries()) {
    if (entry.name == name + ".q.bias") entry.var.value()[0] += delta;
  }
}

TEST_P(MethodContractTest, EachLossTrainsExactlyItsNetworkAndTheMethodsPartOfIt) {
  Fixture f(GetParam());
  const nn::ParameterSet& all = f.learner->checkpoint_parameters();
  // aware methods with hypernetworks: each network's own is trained by that network's loss
  const bool adapter = f.context_method->spec().adapter;
  const bool own_hypernetworks = adapter && GetParam() == "da";
  EXPECT_EQ(!NamesWithPrefix(all, "actor.method.").empty(), own_hypernetworks);
  EXPECT_EQ(!NamesWithPrefix(all, "critic.q1.method.").empty(), own_hypernetworks);
  EXPECT_EQ(!NamesWithPrefix(all, "critic.q2.method.").empty(), own_hypernetworks);
  EXPECT_EQ(!NamesWithPrefix(all, "target_critic.q1.method.").empty(), own_hypernetworks);
  // the inferred methods own an encoder and a dynamics model (DMA*-SH: and its hypernetwork)
  const bool inferred = f.context_method->spec().window > 0;
  EXPECT_EQ(!NamesWithPrefix(all, "method.encoder.").empty(), inferred);
  EXPECT_EQ(!NamesWithPrefix(all, "method.dynamics.hypernetwork.").empty(),
            GetParam() == "dma_star_sh");
  // with each critic in turn the minimum (the actor's gradient passes through one per row)
  for (const char* lower : {"q1", "q2"}) {
    ShiftCritic(*f.learner, lower, -1000.0f);
    Rng rng(2);
    const std::map<std::string, std::vector<std::string>> reach =
        f.learner->LossReach(Batch(rng));
    // the critic loss reaches both critics (and the method's critic parameters), nothing else
    EXPECT_EQ(reach.at("critic"), NamesWithPrefix(all, "critic.")) << lower;
    // the actor loss reaches the actor (and the method's actor part), never a critic
    EXPECT_EQ(reach.at("actor"), NamesWithPrefix(all, "actor.")) << lower;
    EXPECT_EQ(reach.at("temperature"), (std::vector<std::string>{"temperature.log_alpha"}));
    // the method's own loss (the dynamics model's) reaches everything the method owns —
    // encoder, model, hypernetwork — and nothing of SAC's
    const std::vector<std::string> own = NamesWithPrefix(all, "method.");
    if (own.empty()) {
      EXPECT_EQ(reach.count("method"), 0u);
    } else {
      EXPECT_EQ(reach.at("method"), own) << lower;
    }
    ShiftCritic(*f.learner, lower, 1000.0f);
  }
}

TEST_P(MethodContractTest, TargetsArePolyakCopiesOfEverythingThatHasATarget) {
  Fixture f(GetParam());
  const nn::ParameterSet& online = f.learner->critic_parameters();
  const nn::ParameterSet& target = f.learner->target_critic_parameters();
  ASSERT_EQ(online.size(), target.size());
  EXPECT_EQ(Values(online), Values(target));  // copies at construction
  Rng rng(3);
  ASSERT_OK(f.learner->Update(Batch(rng)).status());
  const std::vector<std::vector<float>> target_before = Values(target);
  ASSERT_OK(f.learner->Update(Batch(rng)).status());
  const std::vector<std::vector<float>> online_after = Values(online),
                                        target_after = Values(target);
  const double tau = f.config.tau();
  for (size_t p = 0; p < target_after.size(); ++p) {
    for (size_t i = 0; i < target_after[p].size(); ++i) {
      const double expected = tau * online_after[p][i] + (1 - tau) * target_before[p][i];
      ASSERT_NEAR(target_after[p][i], expected, 1e-6)
          << online.entries()[p].name << "[" << i << "]";
    }
  }
}

TEST_P(MethodContractTest, CheckpointsRoundTripEveryParameterAndOptimizerBitExactly) {
  const std::string dir = std::getenv("TEST_TMPDIR");
  const std::string path = dir + "/" + GetParam() + ".checkpoint";
  Fixture trained(GetParam());
  Rng rng(4);
  for (int i = 0; i < 3; ++i) ASSERT_OK(trained.learner->Update(Batch(rng)).status());
  ASSERT_OK(trained.learner->SaveCheckpoint(path));
  Fixture restored(GetParam(), true, /*seed=*/9);
  ASSERT_NE(Values(restored.learner->checkpoint_parameters()),
            Values(trained.learner->checkpoint_parameters()));
  ASSERT_OK(restored.learner->LoadCheckpoint(path));
  EXPECT_EQ(Values(restored.learner->checkpoint_parameters()),
            Values(trained.learner->checkpoint_parameters()));
  // the optimizer moments and random streams too: the restored learner writes the same
  // bytes, and continues with the same update
  ASSERT_OK(restored.learner->SaveCheckpoint(path + ".again"));
  EXPECT_EQ(*ReadFile(path), *ReadFile(path + ".again"));
  const rl::TransitionBatch next = Batch(rng);
  ASSERT_OK(trained.learner->Update(next).status());
  ASSERT_OK(restored.learner->Update(next).status());
  EXPECT_EQ(Values(restored.learner->checkpoint_parameters()),
            Values(trained.learner->checkpoint_parameters()));
}

TEST_P(MethodContractTest, CompiledUpdatesAreBitIdenticalToEagerOnes) {
  Fixture eager(GetParam(), /*compiled=*/false), compiled(GetParam(), /*compiled=*/true);
  Rng rng(5);
  for (int update = 0; update < 4; ++update) {
    const rl::TransitionBatch batch = Batch(rng);
    ASSERT_OK_AND_ASSIGN(rl::SacMetrics e, eager.learner->Update(batch));
    ASSERT_OK_AND_ASSIGN(rl::SacMetrics c, compiled.learner->Update(batch));
    ASSERT_EQ(e.critic_loss, c.critic_loss) << update;
    ASSERT_EQ(e.actor_loss, c.actor_loss) << update;
    ASSERT_EQ(Values(eager.learner->checkpoint_parameters()),
              Values(compiled.learner->checkpoint_parameters()))
        << update;
  }
}

// With two GEMM threads the method's backward half runs beside SAC's RL steps (and large
// products are split): the numbers must be those of one thread, eager and compiled alike.
TEST_P(MethodContractTest, TwoGemmThreadsGiveTheUpdatesOfOne) {
  for (const bool compiled : {false, true}) {
    Fixture one(GetParam(), compiled), two(GetParam(), compiled);
    Rng rng(6);
    for (int update = 0; update < 4; ++update) {
      const rl::TransitionBatch batch = Batch(rng);
      tensor::SetGemmThreads(1);
      ASSERT_OK_AND_ASSIGN(rl::SacMetrics a, one.learner->Update(batch));
      tensor::SetGemmThreads(2);
      ASSERT_OK_AND_ASSIGN(rl::SacMetrics b, two.learner->Update(batch));
      tensor::SetGemmThreads(1);
      ASSERT_EQ(a.context_loss, b.context_loss) << update;
      ASSERT_EQ(a.critic_loss, b.critic_loss) << update;
      ASSERT_EQ(a.actor_loss, b.actor_loss) << update;
      ASSERT_EQ(Values(one.learner->checkpoint_parameters()),
                Values(two.learner->checkpoint_parameters()))
          << "compiled " << compiled << ", update " << update;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, MethodContractTest, ::testing::ValuesIn(KnownMethods()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param;
                         });

}  // namespace
}  // namespace ctxrl::contextual
