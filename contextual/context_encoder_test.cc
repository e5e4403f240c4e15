#include "contextual/context_encoder.h"

#include <cmath>
#include <set>
#include <vector>

#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "rl/replay_buffer.h"
#include "tensor/random.h"

namespace ctxrl::contextual {
namespace {

using autodiff::Var;
using tensor::Tensor;

constexpr int64_t kObs = 3, kAct = 2, kToken = 2 * kObs + kAct;

// Windows of `k` tokens whose entries are all non-zero and identify (row, token, feature).
rl::TransitionBatch Windows(int64_t rows, int64_t k) {
  rl::TransitionBatch batch;
  batch.window_observations = Tensor::Empty({rows, k, kObs});
  batch.window_actions = Tensor::Empty({rows, k, kAct});
  batch.window_next_observations = Tensor::Empty({rows, k, kObs});
  batch.window_rewards = Tensor::Zeros({rows, k, 1});
  for (int64_t r = 0; r < rows; ++r) {
    for (int64_t t = 0; t < k; ++t) {
      for (int64_t j = 0; j < kObs; ++j) {
        batch.window_observations[(r * k + t) * kObs + j] = 1000.0f * r + 10.0f * t + j + 1;
        batch.window_next_observations[(r * k + t) * kObs + j] =
            1000.0f * r + 10.0f * t + 2 * j + 3;
      }
      for (int64_t j = 0; j < kAct; ++j) batch.window_actions[(r * k + t) * kAct + j] = -(t + 1.0f);
    }
  }
  return batch;
}

EncoderConfig Config(double mask, Norm input, Norm output) {
  EncoderConfig config;
  config.set_mask_rate(mask);
  config.set_input_norm(input);
  config.set_output_norm(output);
  return config;
}

TEST(ContextEncoderTest, TokensAreStateActionAndStateDifference) {
  const Tensor tokens = ContextEncoder::Tokens(Windows(2, 3));
  ASSERT_EQ(tokens.shape(), tensor::Shape({2, 3, kToken}));
  // row 1, token 2: s = 1021, 1022, 1023; a = -3, -3; s' - s = j + 2
  const float* t = tokens.data() + (1 * 3 + 2) * kToken;
  EXPECT_EQ(std::vector<float>(t, t + kToken),
            (std::vector<float>{1021, 1022, 1023, -3, -3, 2, 3, 4}));
}

TEST(ContextEncoderTest, TrainingKeepsKDistinctRandomTokensAndMasksEachPartAtTheRate) {
  const int64_t window = 24, rows = 400;
  Rng init(1), rng(2);
  const ContextEncoder encoder(Config(0.15, NORM_AVG_L1, NORM_SIM_NORM), kObs, kAct, window, init);
  ASSERT_EQ(encoder.subset(), 4);  // int(0.2 · 24)
  const rl::TransitionBatch batch = Windows(rows, window);
  const Tensor tokens = ContextEncoder::Tokens(batch);
  const Tensor chosen = encoder.Inputs(batch, /*training=*/true, rng)[0];
  ASSERT_EQ(chosen.shape(), tensor::Shape({rows, 4, kToken}));
  const int64_t segment_start[3] = {0, kObs, kObs + kAct}, segment_width[3] = {kObs, kAct, kObs};
  int64_t masked[3] = {0, 0, 0}, first_positions[24] = {};
  for (int64_t r = 0; r < rows; ++r) {
    std::set<int64_t> seen;
    for (int64_t j = 0; j < 4; ++j) {
      const float* token = chosen.data() + (r * 4 + j) * kToken;
      // which window token: the Δs part is never a copy of another token's, so find by s, a
      int64_t source = -1;
      for (int64_t t = 0; t < window && source < 0; ++t) {
        const float* original = tokens.data() + (r * window + t) * kToken;
        bool match = true;
        for (int part = 0; part < 3; ++part) {
          const bool zero = token[segment_start[part]] == 0.0f;
          for (int64_t i = 0; !zero && i < segment_width[part]; ++i) {
            match = match && token[segment_start[part] + i] == original[segment_start[part] + i];
          }
        }
        // s and a identify the token (every Δs is the same); with both masked it stays unknown
        if (match && (token[0] != 0 || token[kObs] != 0)) source = t;
      }
      for (int part = 0; part < 3; ++part) {
        const bool zero = token[segment_start[part]] == 0.0f;
        masked[part] += zero;
        // a masked part is zeroed whole
        for (int64_t i = 0; zero && i < segment_width[part]; ++i) {
          EXPECT_EQ(token[segment_start[part] + i], 0.0f);
        }
      }
      if (source >= 0) {
        EXPECT_TRUE(seen.insert(source).second) << "row " << r << " repeats token " << source;
        if (j == 0) ++first_positions[source];
      }
    }
  }
  // each part of each kept token zeroed with p = 0.15: 1600 draws per part, std 14.3
  for (int part = 0; part < 3; ++part) {
    EXPECT_NEAR(masked[part], 0.15 * 1600, 4 * 14.3) << "part " << part;
  }
  // the first kept token is uniform over the window (400 draws, ~16.7 per token)
  int64_t used = 0;
  for (int64_t count : first_positions) used += count > 0;
  EXPECT_GE(used, 20);
}

TEST(ContextEncoderTest, EvaluationIsDeterministicEvenlySpacedAndUnmasked) {
  const int64_t window = 24;
  Rng init(3), rng(4);
  const ContextEncoder encoder(Config(0.4, NORM_AVG_L1, NORM_SIM_NORM), kObs, kAct, window, init);
  const rl::TransitionBatch batch = Windows(3, window);
  const Tensor tokens = ContextEncoder::Tokens(batch);
  Rng untouched = rng;
  const std::vector<Tensor> a = encoder.Inputs(batch, /*training=*/false, rng);
  const std::vector<Tensor> b = encoder.Inputs(batch, /*training=*/false, rng);
  EXPECT_EQ(a[0].ToVector(), b[0].ToVector());
  EXPECT_EQ(rng.UniformInt(1000000), untouched.UniformInt(1000000));  // rng left alone
  const int64_t spaced[4] = {0, 7, 15, 23};
  for (int64_t r = 0; r < 3; ++r) {
    for (int64_t j = 0; j < 4; ++j) {
      for (int64_t i = 0; i < kToken; ++i) {
        ASSERT_EQ(a[0][(r * 4 + j) * kToken + i], tokens[(r * window + spaced[j]) * kToken + i]);
      }
    }
  }
  const Tensor z1 = encoder.Forward({Var::Constant(a[0])}, false).z.value();
  const Tensor z2 = encoder.Forward({Var::Constant(b[0])}, false).z.value();
  EXPECT_EQ(z1.ToVector(), z2.ToVector());
  // SimNorm on z: two simplices of 4
  ASSERT_EQ(z1.shape(), tensor::Shape({3, 8}));
  for (int64_t r = 0; r < 3; ++r) {
    for (int g = 0; g < 2; ++g) {
      float sum = 0;
      for (int i = 0; i < 4; ++i) sum += z1.at(r, g * 4 + i);
      EXPECT_NEAR(sum, 1.0f, 1e-5);
    }
  }
}

TEST(ContextEncoderTest, WindowNormReadsTheWholeWindowAndChoosesTokensByAOneHotProduct) {
  const int64_t window = 10;
  Rng init(5), rng(6);
  const ContextEncoder encoder(Config(0.0, NORM_WINDOW_NORM, NORM_NONE), kObs, kAct, window, init);
  const rl::TransitionBatch batch = Windows(2, window);
  const std::vector<Tensor> inputs = encoder.Inputs(batch, /*training=*/false, rng);
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(inputs[0].shape(), tensor::Shape({2, window, kToken}));
  ASSERT_EQ(inputs[1].shape(), tensor::Shape({2, 2, window}));  // int(0.2 · 10) = 2 tokens
  // evenly spaced: tokens 0 and 9
  EXPECT_EQ(inputs[1][0], 1.0f);
  EXPECT_EQ(inputs[1][window - 1 + window], 1.0f);
  EXPECT_EQ(encoder.Forward({Var::Constant(inputs[0]), Var::Constant(inputs[1])}, false)
                .z.shape(),
            tensor::Shape({2, 8}));
}

TEST(ContextEncoderTest, PearlSamplesInTrainingAndReturnsTheMeanAtEvaluation) {
  EncoderConfig config = Config(0.0, NORM_NONE, NORM_NONE);
  config.set_probabilistic(true);
  Rng init(7), rng(8);
  const ContextEncoder encoder(config, kObs, kAct, 24, init);
  const rl::TransitionBatch batch = Windows(5, 24);
  const std::vector<Tensor> train = encoder.Inputs(batch, true, rng);
  const std::vector<Tensor> eval = encoder.Inputs(batch, false, rng);
  ASSERT_EQ(train.size(), 2u);  // tokens, noise
  const ContextEncoder::Encoding e =
      encoder.Forward({Var::Constant(eval[0]), Var::Constant(eval[1])}, false);
  EXPECT_EQ(e.z.value().ToVector(), e.mean.value().ToVector());
  const ContextEncoder::Encoding t =
      encoder.Forward({Var::Constant(train[0]), Var::Constant(train[1])}, true);
  for (int64_t i = 0; i < t.z.value().size(); ++i) {
    const float expected = t.mean.value()[i] + std::sqrt(t.variance.value()[i]) * train[1][i];
    EXPECT_NEAR(t.z.value()[i], expected, 1e-5);
    EXPECT_GT(t.variance.value()[i], 0.0f);
  }
}

TEST(ContextEncoderTest, GaussianKlMatchesAMonteCarloEstimateOfItsDefinition) {
  // KL(q ‖ p) = E_q[log q(z) − log p(z)] for q = N(μ, σ²), p = N(0, 1), per dimension
  const std::vector<float> mu = {0.0f, 1.5f, -0.7f}, var = {1.0f, 0.25f, 3.0f};
  const Var kl = GaussianKlToStandardNormal(Var::Constant(Tensor::FromVector({1, 3}, mu)),
                                            Var::Constant(Tensor::FromVector({1, 3}, var)));
  Rng rng(9);
  double estimate = 0;
  const int n = 200000;
  for (int d = 0; d < 3; ++d) {
    const double s = std::sqrt(double{var[d]});
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double z = mu[d] + s * rng.Normal();
      const double log_q = -0.5 * std::pow((z - mu[d]) / s, 2) - std::log(s);
      const double log_p = -0.5 * z * z;
      sum += log_q - log_p;
    }
    estimate += sum / n / 3;
  }
  EXPECT_NEAR(kl.value()[0], estimate, 0.01);
  // and its closed form at the standard normal itself is zero
  const Var zero = GaussianKlToStandardNormal(Var::Constant(Tensor::Zeros({2, 2})),
                                              Var::Constant(Tensor::Full({2, 2}, 1.0f)));
  EXPECT_NEAR(zero.value()[0], 0.0f, 1e-7);
}

}  // namespace
}  // namespace ctxrl::contextual
