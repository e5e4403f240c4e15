// File: eval/method_order.h
//
// The order in which every table, figure and report of eval/ lists methods: the paper's
// Table 2 columns first, then any other method.
//
//   report.methods = OrderMethods({"DMA*-SH", "Zeta", "DR", "DMA*-SH"});
//   // {"DR", "DMA*-SH", "Zeta"}
#ifndef CTXRL_EVAL_METHOD_ORDER_H_
#define CTXRL_EVAL_METHOD_ORDER_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace ctxrl::eval {

// The paper's methods as RunResult.method names them, in its Table 2 order.
inline constexpr absl::string_view kPaperMethods[] = {"DR",  "Amago",     "Concat", "DA",
                                                      "DMA", "DMA-Pearl", "DMA*",   "DMA*-SH"};

// `methods` without duplicates: those in kPaperMethods first, in its order, then every other
// name (a variant such as "DMA*-SH [mask0.4]", "Amago (reduced)", an unknown method) in
// byte-wise name order.
std::vector<std::string> OrderMethods(std::vector<std::string> methods);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_METHOD_ORDER_H_
