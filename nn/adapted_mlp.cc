#include "nn/adapted_mlp.h"

#include <set>
#include <variant>

#include "autodiff/ops/activation.h"
#include "autodiff/ops/shape.h"
#include "base/check.h"

namespace ctxrl::nn {
namespace {

std::vector<int64_t> TrunkSizes(int64_t input, const std::vector<int64_t>& hidden) {
  CTXRL_CHECK(input > 0 && !hidden.empty()) << "AdaptedMlp input " << input << " with "
                                            << hidden.size() << " hidden layers";
  std::vector<int64_t> sizes = {input};
  sizes.insert(sizes.end(), hidden.begin(), hidden.end());
  return sizes;
}

LinearWeights<float> Constants(const Linear& layer) {
  return {autodiff::Var::Constant(layer.weight().value()),
          layer.bias().defined() ? autodiff::Var::Constant(layer.bias().value()) : autodiff::Var()};
}

}  // namespace

AdaptedMlp::AdaptedMlp(int64_t input, const std::vector<int64_t>& hidden,
                       const std::vector<HeadSpec>& heads, bool adapter_slot, Rng& rng)
    : adapter_slot_(adapter_slot),
      trunk_(TrunkSizes(input, hidden), rng, Activation::kRelu,
             adapter_slot ? Activation::kNone : Activation::kRelu) {
  CTXRL_CHECK(!heads.empty()) << "AdaptedMlp without heads";
  parameters_.Extend("trunk", trunk_.parameters());
  std::set<std::string> names;
  heads_.reserve(heads.size());
  for (const HeadSpec& head : heads) {
    CTXRL_CHECK(head.size > 0 && names.insert(head.name).second)
        << "AdaptedMlp head '" << head.name << "' of size " << head.size;
    heads_.emplace_back(trunk_.out_features(), head.size, /*bias=*/true, rng);
    parameters_.Extend(head.name, heads_.back().parameters());
  }
}

autodiff::Var AdaptedMlp::Trunk(const autodiff::Var& x, bool frozen) const {
  if (!frozen) return trunk_.Forward(x);
  std::vector<LinearWeights<float>> layers;
  for (const Linear& layer : trunk_.layers()) layers.push_back(Constants(layer));
  return MlpForward(x, layers, trunk_.activation(), trunk_.output_activation());
}

std::vector<autodiff::Var> AdaptedMlp::Heads(const autodiff::Var& h, bool frozen) const {
  std::vector<autodiff::Var> outputs;
  outputs.reserve(heads_.size());
  for (const Linear& head : heads_) {
    if (frozen) {
      const LinearWeights<float> w = Constants(head);
      outputs.push_back(LinearForward(h, w.weight, w.bias));
    } else {
      outputs.push_back(head.Forward(h));
    }
  }
  return outputs;
}

std::vector<autodiff::Var> AdaptedMlp::Forward(const autodiff::Var& x,
                                               const AdapterWeights& adapter, bool frozen) const {
  const bool given = !std::holds_alternative<std::monostate>(adapter);
  CTXRL_CHECK(given == adapter_slot_)
      << "AdaptedMlp " << (adapter_slot_ ? "with" : "without") << " an adapter slot given "
      << (given ? "adapter weights" : "none") << " for input " << x.ShapeString();
  autodiff::Var h = Trunk(x, frozen);
  if (adapter_slot_) h = ApplyAdapter(h, adapter);
  return Heads(h, frozen);
}

std::vector<std::vector<autodiff::Var>> AdaptedMlp::ForwardSharingAdapter(
    const std::vector<const AdaptedMlp*>& networks, const std::vector<autodiff::Var>& xs,
    const GeneratedWeights<float>& weights, const std::vector<bool>& frozen) {
  const int64_t n = static_cast<int64_t>(networks.size());
  CTXRL_CHECK(n >= 1 && xs.size() == networks.size() && frozen.size() == networks.size())
      << "ForwardSharingAdapter of " << n << " networks, " << xs.size() << " inputs";
  const int64_t b = xs[0].dim(0), f = networks[0]->width();
  // rows [B·n, f], sample-major: the n rows of a sample share its weights (nn/adapter.h)
  std::vector<autodiff::Var> rows;
  for (int64_t i = 0; i < n; ++i) {
    CTXRL_CHECK(networks[i]->has_adapter_slot() && networks[i]->width() == f)
        << "ForwardSharingAdapter: network " << i << " of width " << networks[i]->width();
    rows.push_back(autodiff::Reshape(networks[i]->Trunk(xs[i], frozen[i]), {b, 1, f}));
  }
  const autodiff::Var adapted = autodiff::Reshape(
      ApplyAdapter(autodiff::Reshape(autodiff::Concat(rows, 1), {b * n, f}), weights), {b, n, f});
  std::vector<std::vector<autodiff::Var>> outputs;
  for (int64_t i = 0; i < n; ++i) {
    const autodiff::Var h = autodiff::Reshape(autodiff::Slice(adapted, 1, i, 1), {b, f});
    outputs.push_back(networks[i]->Heads(h, frozen[i]));
  }
  return outputs;
}

}  // namespace ctxrl::nn
