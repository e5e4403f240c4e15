// Every op's backward against central finite differences, in double precision, including
// broadcasting, non-contiguous reads (inner-axis slices, permutations), shared
// subexpressions and parameters used twice; plus the test that finds ops nobody checks.
#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "autodiff/gradient_check.h"
#include "autodiff/op.h"
#include "autodiff/ops/ops.h"
#include "base/rng.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::autodiff {
namespace {

using tensor::DTensor;
using tensor::Shape;
using testing::CheckGradient;
using testing::GradientWithin;

// how to draw an input: any value, positive (log, sqrt, div, pow), or away from kinks at 0
enum class Domain { kAny, kPositive, kAwayFromZero };

struct OpCase {
  std::string name;
  std::vector<Shape> shapes;
  std::function<DVar(const std::vector<DVar>&)> fn;
  Domain domain = Domain::kAny;
};

std::vector<DTensor> MakeInputs(const OpCase& c, uint64_t seed) {
  Rng rng(seed);
  std::vector<DTensor> inputs;
  for (const Shape& shape : c.shapes) {
    DTensor x = tensor::RandomNormal<double>(shape, rng);
    for (int64_t i = 0; i < x.size(); ++i) {
      double& v = x.data()[i];
      if (c.domain == Domain::kPositive) v = std::abs(v) + 0.5;
      if (c.domain == Domain::kAwayFromZero) v = (v >= 0 ? 1 : -1) * (std::abs(v) + 0.1);
    }
    inputs.push_back(x);
  }
  return inputs;
}

using V = const std::vector<DVar>&;

std::vector<OpCase> AllCases() {
  return {
      {"add_same", {Shape({3, 4}), Shape({3, 4})}, [](V v) { return v[0] + v[1]; }},
      {"add_bias", {Shape({4, 3}), Shape({3})}, [](V v) { return v[0] + v[1]; }},
      {"add_outer", {Shape({4, 1}), Shape({1, 5})}, [](V v) { return Add(v[0], v[1]); }},
      {"add_scalar_tensor", {Shape(), Shape({2, 3})}, [](V v) { return Add(v[0], v[1]); }},
      {"sub_broadcast", {Shape({2, 3, 4}), Shape({3, 1})}, [](V v) { return v[0] - v[1]; }},
      {"mul_broadcast", {Shape({2, 3, 4}), Shape({3, 1})}, [](V v) { return v[0] * v[1]; }},
      {"mul_rank4", {Shape({2, 1, 3, 2}), Shape({4, 1, 2})}, [](V v) { return v[0] * v[1]; }},
      {"div_broadcast", {Shape({3, 4}), Shape({4})}, [](V v) { return v[0] / v[1]; },
       Domain::kPositive},
      {"neg", {Shape({3, 2})}, [](V v) { return -v[0]; }},
      {"minimum", {Shape({3, 4}), Shape({3, 4})}, [](V v) { return Minimum(v[0], v[1]); }},
      {"scalar_ops", {Shape({3, 2})}, [](V v) { return 3.0 * (v[0] + 2.0) - 1.0; }},
      {"relu", {Shape({4, 5})}, [](V v) { return Relu(v[0]); }, Domain::kAwayFromZero},
      {"leaky_relu", {Shape({4, 5})}, [](V v) { return LeakyRelu(v[0], 0.1); },
       Domain::kAwayFromZero},
      {"tanh", {Shape({4, 5})}, [](V v) { return Tanh(v[0]); }},
      {"sigmoid", {Shape({4, 5})}, [](V v) { return Sigmoid(v[0] * 3.0); }},
      {"softplus", {Shape({4, 5})}, [](V v) { return Softplus(v[0] * 4.0); }},
      {"exp", {Shape({3, 3})}, [](V v) { return Exp(v[0]); }},
      {"log", {Shape({3, 3})}, [](V v) { return Log(v[0]); }, Domain::kPositive},
      {"square", {Shape({3, 3})}, [](V v) { return Square(v[0]); }},
      {"sqrt", {Shape({3, 3})}, [](V v) { return Sqrt(v[0]); }, Domain::kPositive},
      {"abs", {Shape({3, 3})}, [](V v) { return Abs(v[0]); }, Domain::kAwayFromZero},
      // bounds between sample values (|v| > 0.1 keeps them off ±0.05)
      {"clamp", {Shape({4, 4})},
       [](V v) { return Clamp(v[0], -0.05, 0.05) + Clamp(v[0], -5.0, 5.0); },
       Domain::kAwayFromZero},
      {"pow", {Shape({3, 3})}, [](V v) { return Pow(v[0], 2.5); }, Domain::kPositive},
      {"matmul", {Shape({3, 4}), Shape({4, 2})}, [](V v) { return MatMul(v[0], v[1]); }},
      {"matmul_ta", {Shape({4, 3}), Shape({4, 2})},
       [](V v) { return MatMul(v[0], v[1], true, false); }},
      {"matmul_tb", {Shape({3, 4}), Shape({2, 4})},
       [](V v) { return MatMul(v[0], v[1], false, true); }},
      {"matmul_tatb", {Shape({4, 3}), Shape({2, 4})},
       [](V v) { return MatMul(v[0], v[1], true, true); }},
      {"affine", {Shape({3, 4}), Shape({2, 4}), Shape({2})},
       [](V v) { return Affine(v[0], v[1], v[2]); }},
      {"batched_matmul", {Shape({3, 2, 4}), Shape({3, 4, 1})},
       [](V v) { return BatchedMatMul(v[0], v[1]); }},
      {"batched_matmul_shared_b", {Shape({3, 2, 4}), Shape({4, 5})},
       [](V v) { return BatchedMatMul(v[0], v[1]); }},
      {"batched_matmul_shared_a", {Shape({2, 4}), Shape({3, 4, 5})},
       [](V v) { return BatchedMatMul(v[0], v[1]); }},
      {"batched_matmul_transposed", {Shape({3, 4, 2}), Shape({3, 5, 4})},
       [](V v) { return BatchedMatMul(v[0], v[1], true, true); }},
      {"batched_matmul_shared_transposed", {Shape({3, 4, 2}), Shape({5, 4})},
       [](V v) { return BatchedMatMul(v[0], v[1], true, true); }},
      {"sum", {Shape({3, 4})}, [](V v) { return Sum(v[0]); }},
      {"sum_along", {Shape({2, 3, 4})},
       [](V v) { return Sum(v[0], 1, true) + Sum(v[0], -1, true) + Sum(v[0], 0, false); }},
      {"mean", {Shape({2, 3, 4})}, [](V v) { return Mean(v[0], 0) + Mean(v[0]); }},
      {"max_along", {Shape({3, 5})},
       [](V v) { return Max(v[0], 1, true) + Max(v[0], 0, true) + Sum(Max(v[0], 1, false)); }},
      {"min_along", {Shape({3, 5})}, [](V v) { return Min(v[0], 1, true) + Min(v[0], 0, true); }},
      {"softmax", {Shape({3, 4})}, [](V v) { return Softmax(v[0], -1) + Softmax(v[0], 0); }},
      {"softmax_groups", {Shape({5, 2, 4})}, [](V v) { return Softmax(v[0], 2); }},
      {"logsumexp", {Shape({3, 4})},
       [](V v) { return LogSumExp(v[0], 1, true) + LogSumExp(v[0], 0); }},
      {"log_softmax", {Shape({3, 4})}, [](V v) { return LogSoftmax(v[0]); }},
      {"reshape", {Shape({3, 4})}, [](V v) { return Tanh(Reshape(v[0], Shape({2, 6}))); }},
      {"concat", {Shape({2, 3}), Shape({2, 1}), Shape({2, 2})},
       [](V v) { return Concat<double>({v[0], v[1], v[2]}, 1); }},
      {"concat_axis0", {Shape({2, 3}), Shape({1, 3})},
       [](V v) { return Concat<double>({v[0], v[1]}, 0); }},
      // an inner-axis slice reads strided memory
      {"slice_inner", {Shape({3, 6})}, [](V v) { return Slice(v[0], 1, 2, 3); }},
      {"split", {Shape({4, 5})},
       [](V v) {
         auto parts = Split(v[0], 1, {2, 3});
         return MatMul(parts[0], parts[1], true, false);
       }},
      {"index_select", {Shape({4, 3})},
       [](V v) {
         return IndexSelect(v[0], 0, {3, 0, 3, 1}) * 1.5 +
                Sum(IndexSelect(v[0], 1, {2, 2}), 1, true);
       }},
      {"permute", {Shape({2, 3, 4})}, [](V v) { return Permute(v[0], {2, 0, 1}); }},
      {"transpose", {Shape({2, 3, 4})}, [](V v) { return Transpose(v[0]); }},
      {"broadcast_to", {Shape({3, 1})}, [](V v) { return BroadcastTo(v[0], Shape({2, 3, 4})); }},
      {"where", {Shape({2, 3}), Shape({2, 3})},
       [](V v) {
         DTensor mask = DTensor::FromVector({2, 3}, std::vector<double>{1, 0, 0, 1, 1, 0});
         return Where(mask, v[0], v[1] * v[1]);
       }},
      {"mse", {Shape({5, 2}), Shape({5, 2})}, [](V v) { return Mse(v[0], v[1]); }},
      // a parameter used three times, and a shared subexpression
      {"shared_uses", {Shape({3, 3})},
       [](V v) {
         DVar h = Tanh(v[0]);
         return h * h + MatMul(h, v[0]) + v[0];
       }},
      // a two-layer MLP with bias broadcast, the shape of every network here
      {"mlp", {Shape({5, 3}), Shape({3, 4}), Shape({4}), Shape({4, 2})},
       [](V v) { return MatMul(Relu(MatMul(v[0], v[1]) + v[2]), v[3]); }},
  };
}

class OpGradientTest : public ::testing::TestWithParam<OpCase> {};

TEST_P(OpGradientTest, MatchesCentralDifferences) {
  const OpCase& c = GetParam();
  for (uint64_t seed : {1, 2}) {
    EXPECT_THAT(CheckGradient(c.fn, MakeInputs(c, seed)), GradientWithin(1e-6, 1e-8))
        << c.name << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(AllOps, OpGradientTest, ::testing::ValuesIn(AllCases()),
                         [](const ::testing::TestParamInfo<OpCase>& test) {
                           return test.param.name;
                         });

TEST(OpCoverageTest, EveryRegisteredOpHasAGradientCheck) {
  std::set<std::string> checked;
  for (const OpCase& c : AllCases()) {
    std::vector<DVar> params;
    for (const DTensor& x : MakeInputs(c, 1)) params.push_back(DVar::Parameter(x));
    const std::set<std::string> ops = testing::OpsInGraph(c.fn(params));
    checked.insert(ops.begin(), ops.end());
  }
  const std::vector<std::string> registered = RegisteredOps();
  ASSERT_GE(registered.size(), 30u) << "op libraries not linked into this test";
  for (const std::string& op : registered) {
    EXPECT_TRUE(checked.count(op)) << "op '" << op << "' has no gradient check in AllCases()";
  }
}

TEST(GradientCheckTest, DetectsAWrongGradient) {
  // a deliberately wrong rule: forward x², backward claims 3x
  static const OpDef kWrong("test_wrong_square", /*registered=*/false);
  auto wrong = [](const DVar& x) {
    return MakeOp<double>(
        kWrong, x.shape(), {x},
        [](const OpInputs<double>& in, const DTensor& y) {
          y.array() = in.value(0).array().square();
        },
        [](const OpInputs<double>& in, const DTensor&, const DTensor& gy, GradSink<double>& sink) {
          sink.grad(0).array() += 3.0 * in.value(0).array() * gy.array();
        });
  };
  Rng rng(3);
  EXPECT_THAT(
      CheckGradient([&](V v) { return wrong(v[0]); }, {tensor::RandomNormal<double>({3}, rng)}),
      ::testing::Not(GradientWithin(1e-3, 1e-5)));
}

}  // namespace
}  // namespace ctxrl::autodiff
