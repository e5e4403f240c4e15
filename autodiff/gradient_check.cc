#include "autodiff/gradient_check.h"

#include <cmath>
#include <unordered_set>

#include "absl/strings/str_cat.h"
#include "autodiff/op.h"
#include "autodiff/ops/arithmetic.h"
#include "autodiff/ops/reduce.h"
#include "base/check.h"
#include "base/rng.h"
#include "tensor/random.h"

namespace ctxrl::autodiff::testing {
namespace {

using tensor::DTensor;

// the scalar whose gradient is checked: the output itself, or a fixed projection of it
DVar Scalarize(const DVar& out, const DTensor& projection) {
  if (out.value().size() == 1 && out.rank() == 0) return out;
  return Sum(Mul(out, DVar::Constant(projection)));
}

}  // namespace

std::set<std::string> OpsInGraph(const DVar& root) {
  std::set<std::string> ops;
  std::unordered_set<const Node<double>*> seen;
  std::vector<const Node<double>*> stack = {root.node()};
  while (!stack.empty()) {
    const Node<double>* node = stack.back();
    stack.pop_back();
    if (!seen.insert(node).second) continue;
    if (node->op != nullptr) ops.insert(node->op->name);
    for (const auto& input : node->inputs) stack.push_back(input.get());
  }
  return ops;
}

bool GradientCheckResult::Within(double rtol, double atol, std::string* first_failure) const {
  for (size_t i = 0; i < analytic.size(); ++i) {
    for (int64_t j = 0; j < analytic[i].size(); ++j) {
      const double a = analytic[i].data()[j], n = numeric[i].data()[j];
      if (!(std::abs(a - n) <= atol + rtol * std::abs(n))) {
        *first_failure = absl::StrCat("input ", i, " ", analytic[i].ShapeString(), " element ", j,
                                      ": analytic ", a, ", numeric ", n, " (ops: ");
        for (const std::string& op : ops) absl::StrAppend(first_failure, op, " ");
        absl::StrAppend(first_failure, ")");
        return false;
      }
    }
  }
  return true;
}

GradientCheckResult CheckGradient(const DFunction& fn, const std::vector<DTensor>& inputs,
                                  double epsilon) {
  GradientCheckResult result;
  std::vector<DVar> params;
  for (const DTensor& x : inputs) params.push_back(DVar::Parameter(x.Clone()));
  const DVar out = fn(params);
  Rng rng(12345);
  const DTensor projection = tensor::RandomNormal<double>(out.shape(), rng);
  const DVar loss = Scalarize(out, projection);
  result.ops = OpsInGraph(loss);
  loss.Backward();
  for (const DVar& p : params) {
    result.analytic.push_back(p.grad().defined() ? p.grad().Clone()
                                                 : DTensor::Zeros(p.shape()));
  }
  // numeric: perturb one element at a time and re-evaluate without recording a graph
  NoGradScope no_grad;
  std::vector<DVar> probe;
  std::vector<DTensor> values;
  for (const DTensor& x : inputs) {
    values.push_back(x.Clone());
    probe.push_back(DVar::Constant(values.back()));
  }
  auto evaluate = [&] { return Scalarize(fn(probe), projection).value().item(); };
  for (size_t i = 0; i < values.size(); ++i) {
    DTensor grad = DTensor::Zeros(values[i].shape());
    for (int64_t j = 0; j < values[i].size(); ++j) {
      double& v = values[i].data()[j];
      const double saved = v;
      v = saved + epsilon;
      const double plus = evaluate();
      v = saved - epsilon;
      const double minus = evaluate();
      v = saved;
      grad.data()[j] = (plus - minus) / (2 * epsilon);
      const double err = std::abs(grad.data()[j] - result.analytic[i].data()[j]);
      if (err > result.max_abs_error) {
        result.max_abs_error = err;
        result.worst = absl::StrCat("input ", i, " [", j, "]: analytic ",
                                    result.analytic[i].data()[j], ", numeric ", grad.data()[j]);
      }
    }
    result.numeric.push_back(grad);
  }
  return result;
}

}  // namespace ctxrl::autodiff::testing
