#include "nn/adapted_mlp.h"

#include <set>
#include <variant>

#include "autodiff/ops/activation.h"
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

std::vector<autodiff::Var> AdaptedMlp::Forward(const autodiff::Var& x,
                                               const AdapterWeights& adapter, bool frozen) const {
  const bool given = !std::holds_alternative<std::monostate>(adapter);
  CTXRL_CHECK(given == adapter_slot_)
      << "AdaptedMlp " << (adapter_slot_ ? "with" : "without") << " an adapter slot given "
      << (given ? "adapter weights" : "none") << " for input " << x.ShapeString();
  autodiff::Var h;
  if (frozen) {
    std::vector<LinearWeights<float>> layers;
    for (const Linear& layer : trunk_.layers()) layers.push_back(Constants(layer));
    h = MlpForward(x, layers, trunk_.activation(), trunk_.output_activation());
  } else {
    h = trunk_.Forward(x);
  }
  if (adapter_slot_) h = ApplyAdapter(h, adapter);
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

}  // namespace ctxrl::nn
