#include "envs/registry.h"

#include <map>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/synchronization/mutex.h"
#include "base/check.h"

namespace ctxrl::envs {
namespace {

struct Registry {
  absl::Mutex mutex;
  std::map<std::string, EnvFactory, std::less<>> factories ABSL_GUARDED_BY(mutex);
};

// constructed on first use, so registrars in any translation unit may run first
Registry& GlobalRegistry() {
  static Registry* registry = new Registry;
  return *registry;
}

}  // namespace

absl::Status RegisterEnv(absl::string_view name, EnvFactory factory) {
  if (name.empty()) return absl::InvalidArgumentError("cannot register an env with an empty name");
  if (factory == nullptr) {
    return absl::InvalidArgumentError(absl::StrCat("null factory for env '", name, "'"));
  }
  Registry& registry = GlobalRegistry();
  absl::MutexLock lock(&registry.mutex);
  if (!registry.factories.emplace(std::string(name), std::move(factory)).second) {
    return absl::AlreadyExistsError(absl::StrCat("env '", name, "' is already registered"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<Env>> MakeEnv(absl::string_view name) {
  EnvFactory factory;
  {
    Registry& registry = GlobalRegistry();
    absl::MutexLock lock(&registry.mutex);
    auto it = registry.factories.find(name);
    if (it != registry.factories.end()) factory = it->second;
  }
  if (factory == nullptr) {
    return absl::NotFoundError(absl::StrCat("unknown environment '", name,
                                            "'; known: ", absl::StrJoin(RegisteredNames(), ", ")));
  }
  absl::StatusOr<std::unique_ptr<Env>> env = factory();
  if (env.ok() && *env == nullptr) {
    return absl::InternalError(absl::StrCat("factory for env '", name, "' returned null"));
  }
  return env;
}

std::vector<std::string> RegisteredNames() {
  Registry& registry = GlobalRegistry();
  absl::MutexLock lock(&registry.mutex);
  std::vector<std::string> names;
  names.reserve(registry.factories.size());
  for (const auto& entry : registry.factories) names.push_back(entry.first);
  return names;  // std::map keeps them sorted
}

EnvRegistrar::EnvRegistrar(absl::string_view name, EnvFactory factory) {
  const absl::Status status = RegisterEnv(name, std::move(factory));
  CTXRL_CHECK(status.ok()) << status.ToString();
}

}  // namespace ctxrl::envs
