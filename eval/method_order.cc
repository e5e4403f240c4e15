#include "eval/method_order.h"

#include <set>
#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace ctxrl::eval {

std::vector<std::string> OrderMethods(std::vector<std::string> methods) {
  std::set<std::string> others(methods.begin(), methods.end());
  std::vector<std::string> ordered;
  for (absl::string_view paper : kPaperMethods) {
    if (others.erase(std::string(paper)) > 0) ordered.emplace_back(paper);
  }
  ordered.insert(ordered.end(), others.begin(), others.end());
  return ordered;
}

}  // namespace ctxrl::eval
