// File: autodiff/gradient_check.h (testonly)
//
// Checks reverse-mode gradients against central finite differences, in double precision:
//
//   EXPECT_THAT(CheckGradient([](const auto& v) { return Sum(Tanh(v[0])); },
//                             {RandomNormal<double>({4, 3}, rng)}),
//               GradientWithin(/*rtol=*/1e-6, /*atol=*/1e-8));
//
// A non-scalar output is reduced to a scalar by a fixed random projection sum(out ⊙ R), so
// every output element's gradient is exercised. The result also lists the ops of the checked
// graph, which the coverage test uses to find ops that nobody checks.
#ifndef CTXRL_AUTODIFF_GRADIENT_CHECK_H_
#define CTXRL_AUTODIFF_GRADIENT_CHECK_H_

#include <functional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "autodiff/var.h"
#include "gmock/gmock.h"
#include "tensor/tensor.h"

namespace ctxrl::autodiff::testing {

struct GradientCheckResult {
  // The largest |analytic − numeric| / (atol + rtol·|numeric|) is what the matcher compares;
  // these record where the worst absolute disagreement was.
  double max_abs_error = 0.0;
  std::string worst;  // "input 1 [5]: analytic 0.25, numeric 0.2501"
  std::vector<tensor::DTensor> analytic;  // per input
  std::vector<tensor::DTensor> numeric;   // per input
  std::set<std::string> ops;              // op names in the graph
  // True when every element satisfies |a − n| <= atol + rtol·|n|.
  bool Within(double rtol, double atol, std::string* first_failure) const;
};

using DFunction = std::function<DVar(const std::vector<DVar>&)>;

// Evaluates fn on Parameters holding `inputs`, back-propagates, and compares with central
// differences of step `epsilon` on every input element.
GradientCheckResult CheckGradient(const DFunction& fn, const std::vector<tensor::DTensor>& inputs,
                                  double epsilon = 1e-6);

// The op names in the graph that produces `root` (walked before any backward frees it).
std::set<std::string> OpsInGraph(const DVar& root);

MATCHER_P2(GradientWithin, rtol, atol, "has gradients matching finite differences") {
  std::string failure;
  if (arg.Within(rtol, atol, &failure)) return true;
  *result_listener << failure;
  return false;
}

}  // namespace ctxrl::autodiff::testing

#endif  // CTXRL_AUTODIFF_GRADIENT_CHECK_H_
