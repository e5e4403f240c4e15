#include "contextual/method_registry.h"

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "base/check.h"

namespace ctxrl::contextual {
namespace {

// never destroyed: registrations and lookups may come from other static objects' lifetimes
std::map<std::string, RegisteredMethod, std::less<>>& Registry() {
  static auto* registry = new std::map<std::string, RegisteredMethod, std::less<>>();
  return *registry;
}

bool IsRegistryName(absl::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return absl::ascii_islower(c) || absl::ascii_isdigit(c) || c == '_';
  });
}

void Register(RegisteredMethod method) {
  CTXRL_CHECK(IsRegistryName(method.name))
      << "method name '" << method.name << "': expected lower-case letters, digits and '_'";
  CTXRL_CHECK(!method.paper_name.empty()) << "method '" << method.name << "' has no paper name";
  CTXRL_CHECK_GE(method.table_column, 0) << "method '" << method.name << "'";
  CTXRL_CHECK(method.make_method != nullptr || method.make_agent != nullptr)
      << "method '" << method.name << "' has no factory";
  const std::string name = method.name;
  CTXRL_CHECK(Registry().emplace(name, std::move(method)).second)
      << "method '" << name << "' registered twice";
}

}  // namespace

MethodRegistration::MethodRegistration(const char* name, const char* paper_name, int table_column,
                                       ContextMethodMaker make) {
  Register({name, paper_name, table_column, make, nullptr});
}

MethodRegistration::MethodRegistration(const char* name, const char* paper_name, int table_column,
                                       AgentMaker make) {
  Register({name, paper_name, table_column, nullptr, make});
}

const RegisteredMethod* FindRegisteredMethod(absl::string_view name) {
  auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

std::vector<const RegisteredMethod*> RegisteredMethods() {
  std::vector<const RegisteredMethod*> methods;
  for (const auto& [name, method] : Registry()) methods.push_back(&method);
  // the map is by name already: a stable sort on the column leaves ties by name
  std::stable_sort(methods.begin(), methods.end(),
                   [](const RegisteredMethod* a, const RegisteredMethod* b) {
                     return std::make_tuple(a->table_column == 0, a->table_column) <
                            std::make_tuple(b->table_column == 0, b->table_column);
                   });
  return methods;
}

}  // namespace ctxrl::contextual
