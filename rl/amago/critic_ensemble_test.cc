#include "rl/amago/critic_ensemble.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/adam.h"
#include "nn/loss_step.h"
#include "nn/polyak.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/amago/td_target.h"
#include "rl/amago/two_hot.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::DVar;
using autodiff::Var;
using autodiff::testing::CheckGradient;
using autodiff::testing::GradientWithin;
using tensor::DTensor;
using tensor::Tensor;

double LeakyRelu(double x) { return x > 0 ? x : 0.01 * x; }

TEST(CriticEnsembleTest, EachMemberIsOneMlpOnStateDiscountAndClippedAction) {
  Rng rng(1);
  AmagoConfig config;
  config.set_num_critics(3);
  config.add_critic_hidden_sizes(6);
  config.add_critic_hidden_sizes(5);
  const int64_t d = 4, a = 2, out = 3, r = 2, m = 3;
  const CriticEnsemble critics(config, d, a, out, rng);
  const Tensor states = tensor::RandomNormal<float>({r, d}, rng);
  Tensor actions = tensor::RandomUniform<float>({r, m, a}, rng, -1.0, 1.0);
  actions[0] = 1.0f;  // clipped to 0.999
  const Tensor gammas = GammaFeatures({0.5, 0.9, 0.99});
  const Tensor got =
      critics.Forward(Var::Constant(states), Var::Constant(actions), Var::Constant(gammas))
          .value();
  ASSERT_EQ(got.shape(), tensor::Shape({3, r, m, out}));
  const auto& p = critics.parameters().entries();  // in.state, in.gamma, in.action, in.bias, …
  auto w = [&](int index) { return p[static_cast<size_t>(index)].var.value(); };
  for (int64_t c = 0; c < 3; ++c) {
    for (int64_t i = 0; i < r; ++i) {
      for (int64_t k = 0; k < m; ++k) {
        // the input [s, g, a] through one [D + 1 + A, 6] layer
        std::vector<double> input(states.data() + i * d, states.data() + (i + 1) * d);
        input.push_back(gammas[k]);
        for (int64_t j = 0; j < a; ++j) {
          input.push_back(std::clamp(double{actions[(i * m + k) * a + j]}, -0.999, 0.999));
        }
        std::vector<double> h(6);
        for (int64_t o = 0; o < 6; ++o) {
          double sum = w(3)[c * 6 + o];
          for (int64_t q = 0; q < d; ++q) sum += input[q] * w(0)[(c * d + q) * 6 + o];
          sum += input[d] * w(1)[c * 6 + o];
          for (int64_t q = 0; q < a; ++q) sum += input[d + 1 + q] * w(2)[(c * a + q) * 6 + o];
          h[o] = LeakyRelu(sum);
        }
        std::vector<double> h2(5);
        for (int64_t o = 0; o < 5; ++o) {
          double sum = w(5)[c * 5 + o];
          for (int64_t q = 0; q < 6; ++q) sum += h[q] * w(4)[(c * 6 + q) * 5 + o];
          h2[o] = LeakyRelu(sum);
        }
        for (int64_t o = 0; o < out; ++o) {
          double sum = w(7)[c * out + o];
          for (int64_t q = 0; q < 5; ++q) sum += h2[q] * w(6)[(c * 5 + q) * out + o];
          EXPECT_NEAR(got[((c * r + i) * m + k) * out + o], sum, 1e-5);
        }
      }
    }
  }
}

TEST(CriticEnsembleTest, OneSharedActionEqualsItsCopyInEveryColumn) {
  Rng rng(2);
  AmagoConfig config;
  config.add_critic_hidden_sizes(8);
  const CriticEnsemble critics(config, 3, 2, 4, rng);
  const Tensor states = tensor::RandomNormal<float>({5, 3}, rng);
  const Tensor action = tensor::RandomUniform<float>({5, 1, 2}, rng, -1.0, 1.0);
  Tensor copies = Tensor::Empty({5, 7, 2});
  for (int64_t i = 0; i < 5; ++i) {
    for (int64_t k = 0; k < 7; ++k) {
      for (int64_t j = 0; j < 2; ++j) copies[(i * 7 + k) * 2 + j] = action[i * 2 + j];
    }
  }
  const Var gammas = Var::Constant(GammaFeatures({0.1, 0.9, 0.95, 0.97, 0.99, 0.995, 0.999}));
  const Tensor shared =
      critics.Forward(Var::Constant(states), Var::Constant(action), gammas).value();
  const Tensor copied =
      critics.Forward(Var::Constant(states), Var::Constant(copies), gammas).value();
  for (int64_t i = 0; i < shared.size(); ++i) EXPECT_NEAR(shared[i], copied[i], 1e-5);
}

TEST(CriticEnsembleTest, GradientMatchesCentralDifferences) {
  Rng rng(3);
  const int64_t c = 2, d = 3, a = 2, h = 4, out = 3, r = 2, m = 2;
  std::vector<DTensor> inputs = {
      tensor::RandomNormal<double>({r, d}, rng),
      tensor::RandomUniform<double>({r, m, a}, rng, -0.9, 0.9),
      tensor::RandomNormal<double>({c, d, h}, rng),
      tensor::RandomNormal<double>({c, 1, h}, rng),
      tensor::RandomNormal<double>({c, a, h}, rng),
      tensor::RandomNormal<double>({c, 1, h}, rng),
      tensor::RandomNormal<double>({c, h, out}, rng),
      tensor::RandomNormal<double>({c, 1, out}, rng),
  };
  const DTensor gammas = GammaFeatures({0.5, 0.99}).Cast<double>();
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    CriticEnsembleWeights<double> w;
                    w.w_state = v[2];
                    w.w_gamma = v[3];
                    w.w_action = v[4];
                    w.b_in = v[5];
                    w.w = {v[6]};
                    w.b = {v[7]};
                    return CriticEnsembleForward(w, v[0], v[1], DVar::Constant(gammas));
                  },
                  inputs),
              GradientWithin(1e-5, 1e-7));
}

TEST(CriticEnsembleTest, FrozenMembersPassGradientsToTheirInputsOnly) {
  Rng rng(4);
  AmagoConfig config;
  config.add_critic_hidden_sizes(8);
  const CriticEnsemble critics(config, 3, 2, 1, rng);
  const Var actions = Var::Parameter(tensor::RandomUniform<float>({4, 2, 2}, rng, -0.5, 0.5));
  const Var states = Var::Constant(tensor::RandomNormal<float>({4, 3}, rng));
  autodiff::Sum(critics.Forward(states, actions, Var::Constant(GammaFeatures({0.5, 0.9})),
                                /*frozen=*/true))
      .Backward();
  EXPECT_TRUE(actions.grad().defined());
  EXPECT_TRUE(critics.parameters().NamesWithGradient().empty());
}

// A deterministic chain 0 -> 1 -> … -> N-1 -> end with reward 1 per step: under discount g,
// Q_g(i) = reward_multiplier * sum_{k < N - i} g^k. Every head is one column of the same critic.
TEST(CriticEnsembleTest, MultiGammaHeadsConvergeToTheirOwnDiscountedSums) {
  constexpr int kStates = 5;
  const std::vector<double> gammas = {0.5, 0.9, 0.99};
  const int g = 3;
  AmagoConfig config;
  config.set_num_critics(2);
  config.add_critic_hidden_sizes(64);
  config.add_critic_hidden_sizes(64);
  Rng rng(5);
  const TwoHotBins bins(config.num_bins(), config.min_return(), config.max_return());
  CriticEnsemble critics(config, kStates, 1, config.num_bins(), rng);
  CriticEnsemble target(config, kStates, 1, config.num_bins(), rng);
  nn::CopyParameters(critics.parameters(), target.parameters());
  Tensor centres = Tensor::Empty({config.num_bins()});
  for (int i = 0; i < config.num_bins(); ++i) centres[i] = static_cast<float>(bins.centres()[i]);
  // states one-hot, the only action 0; next states one-hot of i + 1 (the last is terminal)
  Tensor states = Tensor::Zeros({kStates, kStates}), next = Tensor::Zeros({kStates, kStates});
  Tensor rewards = Tensor::Full({kStates}, 1.0f), discounts = Tensor::Full({kStates}, 1.0f);
  for (int i = 0; i < kStates; ++i) {
    states[i * kStates + i] = 1.0f;
    if (i + 1 < kStates) next[i * kStates + i + 1] = 1.0f;
  }
  discounts[kStates - 1] = 0.0f;
  const Tensor actions = Tensor::Zeros({kStates, 1, 1});
  const Tensor features = GammaFeatures(gammas);
  auto values = [&](const CriticEnsemble& ensemble, const Tensor& s) {
    // symexp of each member's expectation: [C, R, G]
    const Var logits =
        ensemble.Forward(Var::Constant(s), Var::Constant(actions), Var::Constant(features));
    return SymexpVar(TwoHotExpectation(logits, Var::Constant(centres)))
        .value()
        .Reshape({2, kStates, g});
  };
  nn::LossStep loss(
      [&](const std::vector<Var>& in) {
        const Var logits = critics.Forward(in[0], in[1], Var::Constant(features));
        return std::vector<Var>{autodiff::Mean(TwoHotCrossEntropy(logits, in[2]))};
      },
      /*compiled=*/true);
  nn::AdamOptions options;
  options.learning_rate = 1e-3;
  nn::Adam adam(critics.parameters().vars(), options);
  Rng subsets(6);
  for (int step = 0; step < 2500; ++step) {
    const Tensor q_next = values(target, next).Clone();
    const Tensor y = EnsembleTdTargets(q_next, rewards, discounts, gammas, 10.0,
                                       DrawSubsets(kStates, g, 2, 2, subsets), 2,
                                       SUBSET_REDUCTION_MEAN);
    Tensor labels = Tensor::Empty({kStates, g, config.num_bins()});
    for (int i = 0; i < kStates * g; ++i) bins.Encode(y[i], labels.data() + i * config.num_bins());
    const std::vector<Tensor> in = {states, actions, labels};
    loss.Evaluate(in);
    loss.Backward(critics.parameters().vars());
    adam.Step();
    nn::PolyakUpdate(critics.parameters(), target.parameters(), 0.05);
  }
  const Tensor q = values(critics, states);
  for (int k = 0; k < g; ++k) {
    for (int i = 0; i < kStates; ++i) {
      double expected = 0.0;
      for (int n = 0; n < kStates - i; ++n) expected += 10.0 * std::pow(gammas[k], n);
      for (int c = 0; c < 2; ++c) {
        EXPECT_NEAR(q[(c * kStates + i) * g + k], expected, 0.03 * expected)
            << "gamma " << gammas[k] << " state " << i << " member " << c;
      }
    }
  }
}

}  // namespace
}  // namespace ctxrl::rl::amago
