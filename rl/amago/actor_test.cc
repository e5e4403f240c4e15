#include "rl/amago/actor.h"

#include <cmath>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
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

TEST(ActorTest, EachDiscountOwnsAMeanThenALogStdBlock) {
  // raw [1, G * 2A] = [m0 m0' s0 s0' | m1 m1' s1 s1']
  const Tensor raw =
      Tensor::FromVector({1, 8}, std::vector<float>{1, 2, 0, 0, 3, 4, 100, -100});
  const GaussianHeads<float> heads = SplitGaussianHeads(Var::Constant(raw), 2, 2, -5.0, 2.0);
  ASSERT_EQ(heads.mean.shape(), tensor::Shape({1, 2, 2}));
  EXPECT_EQ(heads.mean.value()[0], 1.0f);
  EXPECT_EQ(heads.mean.value()[1], 2.0f);
  EXPECT_EQ(heads.mean.value()[2], 3.0f);
  EXPECT_EQ(heads.mean.value()[3], 4.0f);
  EXPECT_NEAR(heads.log_std.value()[0], -1.5, 1e-6);  // the middle of [-5, 2]
  EXPECT_NEAR(heads.log_std.value()[2], 2.0, 1e-6);
  EXPECT_NEAR(heads.log_std.value()[3], -5.0, 1e-6);
}

TEST(ActorTest, LogProbIsTorchsTanhTransformedNormal) {
  Rng rng(1);
  const int64_t r = 3, g = 2, a = 2;
  const Tensor mean = tensor::RandomNormal<float>({r, g, a}, rng);
  const Tensor log_std = tensor::RandomUniform<float>({r, g, a}, rng, -1.0, 0.5);
  Tensor actions = tensor::RandomUniform<float>({r, a}, rng, -0.95, 0.95);
  actions[0] = 0.999f;  // clipped to 0.99 before atanh
  const BufferActionTerms terms = MakeBufferActionTerms(actions);
  const Tensor log_prob = TanhGaussianLogProb(GaussianHeads<float>{Var::Constant(mean),
                                                                   Var::Constant(log_std)},
                                              Var::Constant(terms.pre_tanh),
                                              Var::Constant(terms.log_jacobian))
                              .value();
  ASSERT_EQ(log_prob.shape(), tensor::Shape({r, g, 1}));
  for (int64_t i = 0; i < r; ++i) {
    for (int64_t k = 0; k < g; ++k) {
      double expected = 0.0;
      for (int64_t j = 0; j < a; ++j) {
        const double y = std::min(std::max(double{actions[i * a + j]}, -0.99), 0.99);
        const double u = std::atanh(y);
        const double m = mean[(i * g + k) * a + j], s = std::exp(log_std[(i * g + k) * a + j]);
        const double log_normal =
            -0.5 * ((u - m) / s) * ((u - m) / s) - std::log(s) - 0.5 * std::log(2 * M_PI);
        // log |d tanh / du| = log(1 - tanh(u)^2)
        expected += log_normal - std::log(1.0 - std::tanh(u) * std::tanh(u));
      }
      EXPECT_NEAR(log_prob[i * g + k], expected, 1e-4) << i << " " << k;
    }
  }
}

TEST(ActorTest, SamplesAreTanhOfTheReparameterisedGaussianInSampleMajorOrder) {
  const Tensor mean = Tensor::FromVector({1, 2, 1}, std::vector<float>{0.5f, -1.0f});
  const Tensor log_std = Tensor::FromVector({1, 2, 1}, std::vector<float>{0.0f, std::log(2.0f)});
  const Tensor noise = Tensor::FromVector({1, 2, 2, 1}, std::vector<float>{1, 0, -1, 0.5});
  const Tensor a = SampleTanhGaussian(GaussianHeads<float>{Var::Constant(mean),
                                                           Var::Constant(log_std)},
                                      Var::Constant(noise))
                       .value();
  ASSERT_EQ(a.shape(), tensor::Shape({1, 4, 1}));
  EXPECT_NEAR(a[0], std::tanh(1.5), 1e-6);   // sample 0, head 0
  EXPECT_NEAR(a[1], std::tanh(-1.0), 1e-6);  // sample 0, head 1
  EXPECT_NEAR(a[2], std::tanh(-0.5), 1e-6);  // sample 1, head 0
  EXPECT_NEAR(a[3], std::tanh(0.0), 1e-6);   // sample 1, head 1
}

TEST(ActorTest, GradientsMatchCentralDifferences) {
  Rng rng(2);
  const int64_t r = 2, g = 3, a = 2;
  // log std near the middle of its range keeps the log-density (and its rounding) moderate
  const DTensor raw = tensor::RandomNormal<double>({r, g * 2 * a}, rng, 0.0, 0.3);
  const Tensor actions = tensor::RandomUniform<float>({r, a}, rng, -0.9, 0.9);
  const BufferActionTerms terms = MakeBufferActionTerms(actions);
  const DTensor pre_tanh = terms.pre_tanh.Cast<double>();
  const DTensor log_jacobian = terms.log_jacobian.Cast<double>();
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return TanhGaussianLogProb(SplitGaussianHeads(v[0], g, a, -5.0, 2.0),
                                               DVar::Constant(pre_tanh),
                                               DVar::Constant(log_jacobian));
                  },
                  {raw}),
              GradientWithin(1e-5, 1e-7));
  const DTensor noise = tensor::RandomNormal<double>({r, 2, g, a}, rng);
  EXPECT_THAT(CheckGradient(
                  [&](const std::vector<DVar>& v) {
                    return SampleTanhGaussian(SplitGaussianHeads(v[0], g, a, -5.0, 2.0),
                                              DVar::Constant(noise));
                  },
                  {raw}),
              GradientWithin(1e-5, 1e-7));
}

TEST(ActorTest, ForwardGivesOneHeadPerDiscount) {
  Rng rng(3);
  AmagoConfig config;
  config.add_actor_hidden_sizes(8);
  const Actor actor(config, /*state_dim=*/5, /*action_dim=*/2, /*num_gammas=*/7, rng);
  const GaussianHeads<float> heads =
      actor.Forward(Var::Constant(tensor::RandomNormal<float>({4, 5}, rng)));
  EXPECT_EQ(heads.mean.shape(), tensor::Shape({4, 7, 2}));
  EXPECT_EQ(heads.log_std.shape(), tensor::Shape({4, 7, 2}));
  EXPECT_EQ(actor.parameters().size(), 4);  // two Linear layers
}

}  // namespace
}  // namespace ctxrl::rl::amago
