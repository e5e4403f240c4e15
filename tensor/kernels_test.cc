// Broadcasting, reductions, softmax and shape kernels against element-by-element references.
#include <cmath>
#include <vector>

#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/broadcast.h"
#include "tensor/random.h"
#include "tensor/reduce.h"
#include "tensor/shape_ops.h"
#include "tensor/softmax.h"

namespace ctxrl::tensor {
namespace {

using ::testing::ElementsAre;

// value of `x` at the broadcast position of out's multi-index
double At(const DTensor& x, const std::vector<int64_t>& out_index) {
  int64_t flat = 0;
  const int offset = static_cast<int>(out_index.size()) - x.rank();
  for (int i = 0; i < x.rank(); ++i) {
    const int64_t idx = x.dim(i) == 1 ? 0 : out_index[static_cast<size_t>(i + offset)];
    flat = flat * x.dim(i) + idx;
  }
  return x.data()[flat];
}

std::vector<int64_t> Unravel(int64_t flat, const Shape& shape) {
  std::vector<int64_t> index(static_cast<size_t>(shape.rank()));
  for (int i = shape.rank() - 1; i >= 0; --i) {
    index[static_cast<size_t>(i)] = flat % shape.dim(i);
    flat /= shape.dim(i);
  }
  return index;
}

TEST(BroadcastTest, BinaryMatchesElementwiseDefinition) {
  Rng rng(1);
  const std::vector<std::pair<Shape, Shape>> cases = {{Shape({4, 5}), Shape({4, 5})},
                                                      {Shape({4, 5}), Shape({5})},
                                                      {Shape({4, 1}), Shape({1, 5})},
                                                      {Shape({3, 1, 5}), Shape({4, 1})},
                                                      {Shape({2, 3, 4, 5}), Shape({3, 1, 5})},
                                                      {Shape(), Shape({3, 2})},
                                                      {Shape({6, 1}), Shape()}};
  for (const auto& [sa, sb] : cases) {
    DTensor a = RandomNormal<double>(sa, rng), b = RandomNormal<double>(sb, rng);
    const Shape so = BroadcastShapeOrDie(sa, sb, "test");
    DTensor out = DTensor::Zeros(so);
    BroadcastBinary(a, b, out, false, [](const auto& x, const auto& y) { return x * y + x; });
    for (int64_t i = 0; i < out.size(); ++i) {
      const auto idx = Unravel(i, so);
      EXPECT_NEAR(out[i], At(a, idx) * At(b, idx) + At(a, idx), 1e-13)  // FMA contraction
          << sa.ToString() << " " << sb.ToString();
    }
    // accumulate adds on top
    BroadcastBinary(a, b, out, true, [](const auto& x, const auto& y) { return x - y; });
    for (int64_t i = 0; i < out.size(); ++i) {
      const auto idx = Unravel(i, so);
      EXPECT_NEAR(out[i], At(a, idx) * At(b, idx) + 2 * At(a, idx) - At(b, idx), 1e-12);
    }
  }
}

TEST(BroadcastTest, SumToShapeIsTheAdjointOfBroadcasting) {
  // <broadcast(t), s> == <t, SumToShape(s)> for random t, s
  Rng rng(2);
  for (const auto& [target, source] :
       std::vector<std::pair<Shape, Shape>>{{Shape({5}), Shape({4, 5})},
                                            {Shape({4, 1}), Shape({4, 5})},
                                            {Shape({3, 1, 5}), Shape({2, 3, 4, 5})},
                                            {Shape(), Shape({3, 2})},
                                            {Shape({3, 2}), Shape({3, 2})}}) {
    DTensor t = RandomNormal<double>(target, rng), s = RandomNormal<double>(source, rng);
    DTensor bt = BroadcastTo(t, source);
    DTensor st = SumToShape(s, target);
    double lhs = 0, rhs = 0;
    for (int64_t i = 0; i < s.size(); ++i) lhs += bt[i] * s[i];
    for (int64_t i = 0; i < t.size(); ++i) rhs += t[i] * st[i];
    EXPECT_NEAR(lhs, rhs, 1e-10) << target.ToString() << " <- " << source.ToString();
  }
}

TEST(ReduceTest, SumAndMaxAlongAxes) {
  DTensor x = DTensor::FromVector({2, 3}, std::vector<double>{1, 5, 3, -4, 2, 0});
  EXPECT_THAT(SumAlong(x, 0, false).ToVector(), ElementsAre(-3, 7, 3));
  EXPECT_THAT(SumAlong(x, 1, true).ToVector(), ElementsAre(9, -2));
  EXPECT_EQ(SumAlong(x, 1, true).shape(), Shape({2, 1}));
  EXPECT_THAT(MaxAlong(x, -1, false).ToVector(), ElementsAre(5, 2));
  EXPECT_THAT(MaxAlong(x, 0, true).ToVector(), ElementsAre(1, 5, 3));
  EXPECT_DOUBLE_EQ(SumAll(x).item(), 7);
}

TEST(SoftmaxTest, RowsSumToOneAndLogSumExpIsStable) {
  DTensor x = DTensor::FromVector({2, 3}, std::vector<double>{1000, 1001, 1002, -1, 0, 1});
  DTensor p = Softmax(x, -1);
  const double e = std::exp(1.0), z = 1 + e + e * e;
  EXPECT_NEAR(p[0], 1 / z, 1e-12);
  EXPECT_NEAR(p[5], e * e / z, 1e-12);
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  DTensor lse = LogSumExp(x, 1, false);
  EXPECT_NEAR(lse[0], 1000 + std::log(z), 1e-9);
  EXPECT_NEAR(lse[1], -1 + std::log(z), 1e-12);
  DTensor lp = LogSoftmax(x, 1);
  EXPECT_NEAR(lp[3], -std::log(z), 1e-12);
  // along axis 0
  DTensor p0 = Softmax(DTensor::FromVector({2, 1}, std::vector<double>{0, 0}), 0);
  EXPECT_THAT(p0.ToVector(), ElementsAre(0.5, 0.5));
}

TEST(ShapeOpsTest, ConcatSliceRoundTripAlongEveryAxis) {
  Rng rng(3);
  DTensor x = RandomNormal<double>({2, 5, 3}, rng);
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t d = x.dim(axis);
    DTensor a = Slice(x, axis, 0, 1), b = Slice(x, axis, 1, d - 1);
    DTensor joined = Concat<double>({a, b}, axis);
    EXPECT_EQ(joined.ToVector(), x.ToVector()) << axis;
    DTensor acc = DTensor::Zeros(x.shape());
    SliceAdd(b, axis, 1, acc);
    SliceAdd(a, axis, 0, acc);
    EXPECT_EQ(acc.ToVector(), x.ToVector()) << axis;
    // the allocation-free forms: a slice into a given tensor (stored, then added), and back
    DTensor part = DTensor::Full(b.shape(), 7.0);
    SliceInto(x, axis, 1, part, /*accumulate=*/false);
    EXPECT_EQ(part.ToVector(), b.ToVector()) << axis;
    SliceInto(x, axis, 1, part, /*accumulate=*/true);
    for (int64_t i = 0; i < part.size(); ++i) EXPECT_EQ(part[i], 2 * b[i]) << axis;
    DTensor whole = DTensor::Zeros(x.shape());
    CopyIntoSlice(b, axis, 1, whole);
    CopyIntoSlice(a, axis, 0, whole);
    EXPECT_EQ(whole.ToVector(), x.ToVector()) << axis;
  }
  DTensor m = DTensor::FromVector({2, 3}, std::vector<double>{0, 1, 2, 3, 4, 5});
  EXPECT_THAT(Slice(m, 1, 1, 2).ToVector(), ElementsAre(1, 2, 4, 5));
}

TEST(ShapeOpsTest, IndexSelectAndIndexAddAreAdjoint) {
  DTensor m = DTensor::FromVector({3, 2}, std::vector<double>{0, 1, 2, 3, 4, 5});
  const std::vector<int64_t> idx = {2, 0, 2};
  EXPECT_THAT(IndexSelect(m, 0, idx).ToVector(), ElementsAre(4, 5, 0, 1, 4, 5));
  EXPECT_THAT(IndexSelect(m, 1, std::vector<int64_t>{1}).ToVector(), ElementsAre(1, 3, 5));
  DTensor acc = DTensor::Zeros({3, 2});
  IndexAdd(DTensor::Full({3, 2}, 1.0), 0, idx, acc);
  EXPECT_THAT(acc.ToVector(), ElementsAre(1, 1, 0, 0, 2, 2));
}

TEST(ShapeOpsTest, PermuteMovesAxes) {
  DTensor m = DTensor::FromVector({2, 3}, std::vector<double>{0, 1, 2, 3, 4, 5});
  EXPECT_THAT(Permute(m, std::vector<int>{1, 0}).ToVector(), ElementsAre(0, 3, 1, 4, 2, 5));
  Rng rng(4);
  DTensor x = RandomNormal<double>({2, 3, 4, 5}, rng);
  const std::vector<int> p = {2, 0, 3, 1};
  DTensor y = Permute(x, p);
  EXPECT_EQ(y.shape(), Shape({4, 2, 5, 3}));
  EXPECT_EQ(Permute(y, InversePermutation(p)).ToVector(), x.ToVector());
  // the last axis kept (copied as whole rows): [batch, time, features] -> time-major
  const DTensor z = Permute(x.Reshape({6, 4, 5}), std::vector<int>{1, 0, 2});
  ASSERT_EQ(z.shape(), Shape({4, 6, 5}));
  for (int64_t t = 0; t < 4; ++t)
    for (int64_t b = 0; b < 6; ++b)
      for (int64_t f = 0; f < 5; ++f) EXPECT_EQ(z[(t * 6 + b) * 5 + f], x[(b * 4 + t) * 5 + f]);
  // into a tensor of the permuted shape: the same values
  DTensor into = DTensor::Full({4, 2, 5, 3}, -1.0);
  PermuteInto(x, p, into);
  EXPECT_EQ(into.ToVector(), y.ToVector());
}

TEST(KernelsDeathTest, IncompatibleShapesAreNamed) {
  DTensor a = DTensor::Zeros({3, 2}), b = DTensor::Zeros({3});
  EXPECT_DEATH(BroadcastShapeOrDie(a.shape(), b.shape(), "Add"),
               "Add: shapes \\[3, 2\\] and \\[3\\] do not broadcast");
  EXPECT_DEATH(Concat<double>({a, DTensor::Zeros({2, 3})}, 0), "Concat along axis 0");
  EXPECT_DEATH(PermuteInto(a, std::vector<int>{1, 0}, DTensor::Zeros({3, 2})),
               "Permute of \\[3, 2\\] into \\[3, 2\\]: expected \\[2, 3\\]");
  EXPECT_DEATH(Permute(a, std::vector<int>{0, 0}), "Permute: not a permutation of 2 axes");
}

}  // namespace
}  // namespace ctxrl::tensor
