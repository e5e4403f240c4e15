#include "nn/hypernetwork.h"

#include <utility>

#include "autodiff/ops/shape.h"
#include "base/check.h"
#include "nn/internal/rows_view.h"

namespace ctxrl::nn {
namespace {

std::vector<int64_t> MlpSizes(int64_t condition, const std::vector<int64_t>& hidden, int64_t out) {
  std::vector<int64_t> sizes = {condition};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  sizes.push_back(out);
  return sizes;
}

}  // namespace

int64_t NumGenerated(const std::vector<GeneratedShape>& shapes) {
  int64_t n = 0;
  for (const GeneratedShape& s : shapes) n += s.shape.num_elements();
  return n;
}

template <typename T>
const autodiff::BasicVar<T>& GeneratedWeights<T>::Get(const std::string& name) const {
  std::string known;
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return tensors[i];
    known += (i == 0 ? "" : ", ") + names[i];
  }
  CTXRL_CHECK(false) << "no generated tensor '" << name << "'; have: " << known;
  return tensors.front();
}

template <typename T>
GeneratedWeights<T> GeneratedWeights<T>::Detached() const {
  GeneratedWeights<T> out;
  out.names = names;
  for (const autodiff::BasicVar<T>& t : tensors) out.tensors.push_back(autodiff::Detach(t));
  return out;
}

template <typename T>
GeneratedWeights<T> SplitGenerated(const autodiff::BasicVar<T>& flat,
                                   const std::vector<GeneratedShape>& shapes) {
  const int64_t n = NumGenerated(shapes);
  CTXRL_CHECK(flat.rank() == 2 && flat.dim(1) == n)
      << "generated output " << flat.ShapeString() << " for " << shapes.size() << " tensors of "
      << n << " numbers";
  const int64_t batch = flat.dim(0);
  std::vector<int64_t> sizes;
  for (const GeneratedShape& s : shapes) sizes.push_back(s.shape.num_elements());
  const std::vector<autodiff::BasicVar<T>> parts = autodiff::Split(flat, 1, sizes);
  GeneratedWeights<T> out;
  for (size_t i = 0; i < shapes.size(); ++i) {
    std::vector<int64_t> dims = {batch};
    for (int64_t d : shapes[i].shape.dims()) dims.push_back(d);
    out.names.push_back(shapes[i].name);
    out.tensors.push_back(autodiff::Reshape(parts[i], tensor::Shape(dims)));
  }
  return out;
}

template <typename T>
GeneratedWeights<T> FactoredWeights<T>::Materialize() const {
  // the output layer block by block, on views of its weight rows: each generated tensor is
  // one GEMM written in place, equal to slicing the flat output but without the copies
  const int64_t batch = hidden.dim(0);
  GeneratedWeights<T> out;
  int64_t offset = 0;
  for (const GeneratedShape& s : shapes) {
    const int64_t n = s.shape.num_elements();
    const autodiff::BasicVar<T> bias = output.bias.defined()
                                           ? internal::RowsView(output.bias, offset, n)
                                           : autodiff::BasicVar<T>();
    const autodiff::BasicVar<T> block =
        LinearForward(hidden, internal::RowsView(output.weight, offset, n), bias);
    std::vector<int64_t> dims = {batch};
    for (int64_t d : s.shape.dims()) dims.push_back(d);
    out.names.push_back(s.name);
    out.tensors.push_back(autodiff::Reshape(block, tensor::Shape(dims)));
    offset += n;
  }
  return out;
}

template <typename T>
FactoredWeights<T> HyperNetworkFactored(const autodiff::BasicVar<T>& z,
                                        const std::vector<LinearWeights<T>>& layers,
                                        const std::vector<GeneratedShape>& shapes) {
  CTXRL_CHECK(!layers.empty()) << "hypernetwork with no layers";
  const LinearWeights<T>& last = layers.back();
  CTXRL_CHECK(last.weight.rank() == 2 && last.weight.dim(0) == NumGenerated(shapes))
      << "hypernetwork output layer " << last.weight.ShapeString() << " for "
      << NumGenerated(shapes) << " generated numbers";
  autodiff::BasicVar<T> hidden = z;
  if (layers.size() > 1) {
    const std::vector<LinearWeights<T>> trunk(layers.begin(), layers.end() - 1);
    hidden = MlpForward(z, trunk, Activation::kRelu, Activation::kRelu);
  }
  return {hidden, last, shapes, /*formed=*/{}};
}

template <typename T>
GeneratedWeights<T> HyperNetworkForward(const autodiff::BasicVar<T>& z,
                                        const std::vector<LinearWeights<T>>& layers,
                                        const std::vector<GeneratedShape>& shapes) {
  return HyperNetworkFactored(z, layers, shapes).Materialize();
}

template struct GeneratedWeights<float>;
template struct GeneratedWeights<double>;
template struct FactoredWeights<float>;
template struct FactoredWeights<double>;
template FactoredWeights<float> HyperNetworkFactored(const autodiff::BasicVar<float>&,
                                                     const std::vector<LinearWeights<float>>&,
                                                     const std::vector<GeneratedShape>&);
template FactoredWeights<double> HyperNetworkFactored(const autodiff::BasicVar<double>&,
                                                      const std::vector<LinearWeights<double>>&,
                                                      const std::vector<GeneratedShape>&);
template GeneratedWeights<float> SplitGenerated(const autodiff::BasicVar<float>&,
                                                const std::vector<GeneratedShape>&);
template GeneratedWeights<double> SplitGenerated(const autodiff::BasicVar<double>&,
                                                 const std::vector<GeneratedShape>&);
template GeneratedWeights<float> HyperNetworkForward(const autodiff::BasicVar<float>&,
                                                     const std::vector<LinearWeights<float>>&,
                                                     const std::vector<GeneratedShape>&);
template GeneratedWeights<double> HyperNetworkForward(const autodiff::BasicVar<double>&,
                                                      const std::vector<LinearWeights<double>>&,
                                                      const std::vector<GeneratedShape>&);

HyperNetwork::HyperNetwork(int64_t condition, std::vector<GeneratedShape> targets, Rng& rng,
                           const std::vector<int64_t>& hidden)
    : targets_(std::move(targets)),
      mlp_(MlpSizes(condition, hidden, NumGenerated(targets_)), rng, Activation::kRelu,
           Activation::kNone) {
  CTXRL_CHECK(!targets_.empty()) << "HyperNetwork with nothing to generate";
  for (const Linear& l : mlp_.layers()) weights_.push_back({l.weight(), l.bias()});
}

GeneratedWeights<float> HyperNetwork::Forward(const autodiff::Var& z) const {
  return HyperNetworkForward(z, weights_, targets_);
}

FactoredWeights<float> HyperNetwork::Factored(const autodiff::Var& z) const {
  return HyperNetworkFactored(z, weights_, targets_);
}

}  // namespace ctxrl::nn
