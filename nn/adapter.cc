#include "nn/adapter.h"

#include <algorithm>
#include <string>
#include <variant>

#include "autodiff/ops/activation.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/matmul.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/internal/generated_adapter.h"
#include "nn/internal/rows_view.h"
#include "nn/linear.h"

namespace ctxrl::nn {
namespace {

// k if `shapes` are AdapterParameterShapes(f, k) for some k, else 0
int64_t AdapterBottleneck(const std::vector<GeneratedShape>& shapes, int64_t f) {
  const int64_t k = shapes.empty() || shapes[0].shape.rank() != 2 ? 0 : shapes[0].shape.dim(0);
  if (k <= 0 || f <= 0) return 0;
  const std::vector<GeneratedShape> expected = AdapterParameterShapes(f, k);
  if (shapes.size() != expected.size()) return 0;
  for (size_t i = 0; i < shapes.size(); ++i) {
    if (shapes[i].name != expected[i].name || !(shapes[i].shape == expected[i].shape)) return 0;
  }
  return k;
}

// "W1 [32, 256], b1 [32], …"
std::string ShapesString(const std::vector<GeneratedShape>& shapes) {
  std::string out;
  for (const GeneratedShape& s : shapes) {
    out += (out.empty() ? "" : ", ") + s.name + " " + s.shape.ToString();
  }
  return out;
}

}  // namespace

std::vector<GeneratedShape> AdapterParameterShapes(int64_t features, int64_t bottleneck) {
  CTXRL_CHECK(features > 0 && bottleneck > 0) << "adapter " << features << " -> " << bottleneck;
  return {{"W1", tensor::Shape({bottleneck, features})},
          {"b1", tensor::Shape({bottleneck})},
          {"W2", tensor::Shape({features, bottleneck})},
          {"b2", tensor::Shape({features})}};
}

template <typename T>
autodiff::BasicVar<T> AdapterForward(const autodiff::BasicVar<T>& h,
                                     const autodiff::BasicVar<T>& w1,
                                     const autodiff::BasicVar<T>& b1,
                                     const autodiff::BasicVar<T>& w2,
                                     const autodiff::BasicVar<T>& b2, W2Layout layout) {
  CTXRL_CHECK_EQ(h.rank(), 2) << "adapter input " << h.ShapeString();
  const bool transposed = layout == W2Layout::kTransposed;
  const int64_t batch = h.dim(0), f = h.dim(1);
  CTXRL_CHECK(w1.rank() == 3 && w1.dim(0) >= 1 && batch % w1.dim(0) == 0 && w1.dim(2) == f)
      << "adapter W1 " << w1.ShapeString() << " for input " << h.ShapeString();
  const int64_t groups = w1.dim(0), k = w1.dim(1);
  CTXRL_CHECK(b1.rank() == 2 && b1.dim(0) == groups && b1.dim(1) == k && w2.rank() == 3 &&
              w2.dim(0) == groups && w2.dim(1) == (transposed ? k : f) &&
              w2.dim(2) == (transposed ? f : k) && b2.rank() == 2 && b2.dim(0) == groups &&
              b2.dim(1) == f)
      << "adapter tensors for input " << h.ShapeString() << ": W1 " << w1.ShapeString() << " b1 "
      << b1.ShapeString() << (transposed ? " W2T " : " W2 ") << w2.ShapeString() << " b2 "
      << b2.ShapeString();
  if (groups == batch) {
    // per-sample matrix-vector products as batched GEMMs with n = 1
    const autodiff::BasicVar<T> u = autodiff::Relu(
        autodiff::Reshape(autodiff::BatchedMatMul(w1, autodiff::Reshape(h, {batch, f, 1})),
                          {batch, k}) +
        b1);
    return autodiff::Reshape(autodiff::BatchedMatMul(w2, autodiff::Reshape(u, {batch, k, 1}),
                                                     /*transpose_a=*/transposed),
                             {batch, f}) +
           b2;
  }
  // rows in `groups` consecutive blocks of r, each block sharing its weights: one product of
  // [r, f]·W1ᵀ per block instead of r matrix-vector products
  const int64_t r = batch / groups;
  const autodiff::BasicVar<T> u =
      autodiff::Relu(autodiff::BatchedMatMul(autodiff::Reshape(h, {groups, r, f}), w1, false,
                                             /*transpose_b=*/true) +
                     autodiff::Reshape(b1, {groups, 1, k}));
  return autodiff::Reshape(autodiff::BatchedMatMul(u, w2, false, /*transpose_b=*/!transposed) +
                               autodiff::Reshape(b2, {groups, 1, f}),
                           {batch, f});
}

template <typename T>
GeneratedWeights<T> FormAdapterWeights(const FactoredWeights<T>& weights) {
  const std::vector<GeneratedShape>& shapes = weights.shapes;
  const int64_t f = shapes.empty() || shapes[0].shape.rank() != 2 ? 0 : shapes[0].shape.dim(1);
  const int64_t k = AdapterBottleneck(shapes, f);
  CTXRL_CHECK(k > 0) << "FormAdapterWeights of " << ShapesString(shapes) << ": not an adapter's";
  // as Materialize forms them, block by block on views of the output layer's rows, except that
  // W2's rows (one per W2[j, i], j-major) are first put i-major, so that its GEMM writes W2ᵀ
  const int64_t batch = weights.hidden.dim(0), m = weights.hidden.dim(1);
  GeneratedWeights<T> formed;
  formed.names = FormedAdapterNames();
  int64_t offset = 0;
  for (const GeneratedShape& s : shapes) {
    const int64_t n = s.shape.num_elements();
    autodiff::BasicVar<T> rows = internal::RowsView(weights.output.weight, offset, n);
    autodiff::BasicVar<T> bias = weights.output.bias.defined()
                                     ? internal::RowsView(weights.output.bias, offset, n)
                                     : autodiff::BasicVar<T>();
    std::vector<int64_t> dims = {batch};
    for (int64_t d : s.shape.dims()) dims.push_back(d);
    if (s.name == "W2") {
      rows = autodiff::Reshape(autodiff::Permute(autodiff::Reshape(rows, {f, k, m}), {1, 0, 2}),
                               {k * f, m});
      if (bias.defined()) {
        bias = autodiff::Reshape(autodiff::Transpose(autodiff::Reshape(bias, {f, k})), {k * f});
      }
      dims = {batch, k, f};
    }
    formed.tensors.push_back(
        autodiff::Reshape(LinearForward(weights.hidden, rows, bias), tensor::Shape(dims)));
    offset += n;
  }
  return formed;
}

std::vector<std::string> FormedAdapterNames() { return {"W1", "b1", "W2T", "b2"}; }

template <typename T>
autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>& h,
                                   const GeneratedWeights<T>& weights) {
  const bool transposed =
      std::find(weights.names.begin(), weights.names.end(), "W2T") != weights.names.end();
  return autodiff::Relu(h +
                        AdapterForward(h, weights.Get("W1"), weights.Get("b1"),
                                       weights.Get(transposed ? "W2T" : "W2"), weights.Get("b2"),
                                       transposed ? W2Layout::kTransposed : W2Layout::kGenerated));
}

template <typename T>
autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>& h,
                                   const FactoredWeights<T>& weights) {
  CTXRL_CHECK_EQ(h.rank(), 2) << "adapter input " << h.ShapeString();
  const std::vector<GeneratedShape>& shapes = weights.shapes;
  const int64_t k = AdapterBottleneck(shapes, h.dim(1));
  CTXRL_CHECK(k > 0) << "factored weights " << ShapesString(shapes)
                     << " are not an adapter's for input " << h.ShapeString();
  const bool formed = !weights.formed.tensors.empty();
  return autodiff::Relu(
      h + internal::GeneratedAdapter(
              h, weights.hidden, weights.output.weight, weights.output.bias, k,
              formed ? weights.formed.Get("W2T") : autodiff::BasicVar<T>(),
              formed ? weights.formed.Get("b2") : autodiff::BasicVar<T>()));
}

#define CTXRL_NN_INSTANTIATE_ADAPTER(T)                                                         \
  template autodiff::BasicVar<T> AdapterForward(                                                \
      const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&, \
      const autodiff::BasicVar<T>&, const autodiff::BasicVar<T>&, W2Layout);                    \
  template GeneratedWeights<T> FormAdapterWeights(const FactoredWeights<T>&);                   \
  template autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>&,                     \
                                              const GeneratedWeights<T>&);                      \
  template autodiff::BasicVar<T> ApplyAdapter(const autodiff::BasicVar<T>&,                     \
                                              const FactoredWeights<T>&);
CTXRL_NN_INSTANTIATE_ADAPTER(float)
CTXRL_NN_INSTANTIATE_ADAPTER(double)
#undef CTXRL_NN_INSTANTIATE_ADAPTER

autodiff::Var ApplyAdapter(const autodiff::Var& h, const AdapterWeights& weights) {
  CTXRL_CHECK(!std::holds_alternative<std::monostate>(weights))
      << "ApplyAdapter without weights for input " << h.ShapeString();
  if (const auto* formed = std::get_if<GeneratedWeights<float>>(&weights)) {
    return ApplyAdapter(h, *formed);
  }
  return ApplyAdapter(h, std::get<FactoredWeights<float>>(weights));
}

}  // namespace ctxrl::nn
