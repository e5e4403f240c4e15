#include "rl/amago/backbone.h"

#include <cmath>
#include <vector>

#include "autodiff/ops/ops.h"
#include "autodiff/var.h"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "rl/amago/amago_config.pb.h"
#include "tensor/random.h"
#include "tensor/tensor.h"

namespace ctxrl::rl::amago {
namespace {

using autodiff::Var;
using tensor::Tensor;

constexpr int64_t kBatch = 2, kTime = 5, kIn = 7;

AmagoConfig Small(TrajEncoderKind kind) {
  AmagoConfig config;
  config.add_tstep_hidden_sizes(12);
  config.set_tstep_output_dim(8);
  config.set_traj_encoder(kind);
  config.set_gru_hidden(10);
  config.set_state_dim(6);
  config.set_ff_hidden(16);
  return config;
}

double Distance(const Tensor& a, const Tensor& b, int64_t from, int64_t count) {
  double d = 0.0;
  for (int64_t i = from; i < from + count; ++i) d += std::fabs(a[i] - b[i]);
  return d;
}

TEST(BackboneTest, ForwardLastIsForwardsLastStep) {
  for (TrajEncoderKind kind : {TRAJ_ENCODER_GRU, TRAJ_ENCODER_FF}) {
    Rng rng(1);
    const Backbone backbone(Small(kind), kIn, rng);
    const Var x = Var::Constant(tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng));
    Tensor keep = Tensor::Full({kBatch, kTime, 1}, 1.0f);
    keep[1 * kTime + 2] = 0.0f;
    const Tensor all = backbone.Forward(x, Var::Constant(keep)).value();
    const Tensor last = backbone.ForwardLast(x, Var::Constant(keep)).value();
    ASSERT_EQ(all.shape(), tensor::Shape({kBatch, kTime, 6}));
    ASSERT_EQ(last.shape(), tensor::Shape({kBatch, 6}));
    for (int64_t b = 0; b < kBatch; ++b) {
      for (int64_t j = 0; j < 6; ++j) {
        EXPECT_NEAR(last[b * 6 + j], all[(b * kTime + kTime - 1) * 6 + j], 1e-5) << kind;
      }
    }
  }
}

TEST(BackboneTest, GruStepsAfterAnEpisodeStartForgetTheStepsBeforeIt) {
  Rng rng(2);
  const Backbone backbone(Small(TRAJ_ENCODER_GRU), kIn, rng);
  EXPECT_TRUE(backbone.recurrent());
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  Tensor perturbed = x.Clone();
  for (int64_t j = 0; j < kIn; ++j) perturbed[0 * kIn + j] += 1.0f;  // step 0 of each sample
  for (int64_t j = 0; j < kIn; ++j) perturbed[(kTime + 0) * kIn + j] += 1.0f;
  Tensor keep = Tensor::Full({kBatch, kTime, 1}, 1.0f);
  keep[1 * kTime + 2] = 0.0f;  // sample 1: a new episode at step 2
  const Var k = Var::Constant(keep);
  const Tensor a = backbone.Forward(Var::Constant(x), k).value();
  const Tensor b = backbone.Forward(Var::Constant(perturbed), k).value();
  // sample 0 remembers its first step at its last; sample 1 from step 2 on does not
  EXPECT_GT(Distance(a, b, (0 * kTime + kTime - 1) * 6, 6), 1e-4);
  EXPECT_GT(Distance(a, b, (1 * kTime + 1) * 6, 6), 1e-4);
  for (int64_t t = 2; t < kTime; ++t) EXPECT_EQ(Distance(a, b, (1 * kTime + t) * 6, 6), 0.0) << t;
}

TEST(BackboneTest, FeedForwardEncoderReadsEachStepAlone) {
  Rng rng(3);
  const Backbone backbone(Small(TRAJ_ENCODER_FF), kIn, rng);
  EXPECT_FALSE(backbone.recurrent());
  const Tensor x = tensor::RandomNormal<float>({kBatch, kTime, kIn}, rng);
  Tensor perturbed = x.Clone();
  for (int64_t j = 0; j < kIn; ++j) perturbed[2 * kIn + j] += 1.0f;  // sample 0, step 2
  const Var k = Var::Constant(Tensor::Full({kBatch, kTime, 1}, 1.0f));
  const Tensor a = backbone.Forward(Var::Constant(x), k).value();
  const Tensor b = backbone.Forward(Var::Constant(perturbed), k).value();
  for (int64_t t = 0; t < kTime; ++t) {
    if (t == 2) {
      EXPECT_GT(Distance(a, b, t * 6, 6), 1e-4);
    } else {
      EXPECT_EQ(Distance(a, b, t * 6, 6), 0.0) << t;
    }
  }
}

}  // namespace
}  // namespace ctxrl::rl::amago
