#include "nn/polyak.h"

#include <vector>

#include "gtest/gtest.h"
#include "tensor/tensor.h"

namespace ctxrl::nn {
namespace {

using tensor::Tensor;

ParameterSet TwoParameters(float a, float b) {
  ParameterSet set;
  set.Add("w", Tensor::Full({2, 2}, a));
  set.Add("b", Tensor::Full({3}, b));
  return set;
}

TEST(PolyakTest, MovesTargetTauOfTheWayToOnline) {
  const ParameterSet online = TwoParameters(1.0f, -2.0f);
  const ParameterSet target = TwoParameters(0.0f, 2.0f);
  PolyakUpdate(online, target, 0.25);
  // 0.25·1 + 0.75·0 and 0.25·(−2) + 0.75·2
  EXPECT_FLOAT_EQ(target.entries()[0].var.value()[3], 0.25f);
  EXPECT_FLOAT_EQ(target.entries()[1].var.value()[0], 1.0f);
  EXPECT_FLOAT_EQ(online.entries()[0].var.value()[0], 1.0f);  // online untouched
  PolyakUpdate(online, target, 0.25);
  EXPECT_FLOAT_EQ(target.entries()[0].var.value()[0], 0.25f + 0.75f * 0.25f);
}

TEST(PolyakTest, TauOneCopiesAndTauZeroKeeps) {
  const ParameterSet online = TwoParameters(3.0f, 4.0f);
  const ParameterSet target = TwoParameters(0.5f, 0.5f);
  PolyakUpdate(online, target, 0.0);
  EXPECT_EQ(target.entries()[0].var.value()[0], 0.5f);
  PolyakUpdate(online, target, 1.0);
  EXPECT_EQ(target.entries()[0].var.value()[0], 3.0f);
  EXPECT_EQ(target.entries()[1].var.value()[2], 4.0f);
}

TEST(PolyakTest, CopyParametersCopiesValuesNotBuffers) {
  const ParameterSet from = TwoParameters(7.0f, 8.0f);
  const ParameterSet to = TwoParameters(0.0f, 0.0f);
  CopyParameters(from, to);
  EXPECT_EQ(to.entries()[1].var.value()[1], 8.0f);
  from.entries()[1].var.value().Fill(1.0f);
  EXPECT_EQ(to.entries()[1].var.value()[1], 8.0f);
}

TEST(PolyakDeathTest, MismatchedNamesOrShapesAreNamed) {
  const ParameterSet online = TwoParameters(1, 1);
  ParameterSet renamed;
  renamed.Add("w", Tensor::Zeros({2, 2}));
  renamed.Add("bias", Tensor::Zeros({3}));
  EXPECT_DEATH(PolyakUpdate(online, renamed, 0.5), "'b'.*'bias'");
  ParameterSet reshaped;
  reshaped.Add("w", Tensor::Zeros({4}));
  reshaped.Add("b", Tensor::Zeros({3}));
  EXPECT_DEATH(CopyParameters(online, reshaped), "'w' is \\[2, 2\\].*\\[4\\]");
  EXPECT_DEATH(PolyakUpdate(online, TwoParameters(0, 0), 1.5), "tau");
}

}  // namespace
}  // namespace ctxrl::nn
