// File: envs/registry.h
//
// The environment registry: maps names ("di", "ode", "cartpole", ...) to factories. Each env
// library registers its envs at static-initialisation time with CTXRL_REGISTER_ENV, so a
// binary knows exactly the envs it links; such libraries must be built with
// `alwayslink = 1`, or the linker drops the unreferenced registrar objects.
//
//   // in envs/ode.cc
//   CTXRL_REGISTER_ENV("ode", [] { return MakeOde(); });
//
//   // anywhere
//   CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Env> env, MakeEnv("ode"));
//
// Registration is for static initialisation; lookups (MakeEnv, RegisteredNames) are
// thread-safe.
#ifndef CTXRL_ENVS_REGISTRY_H_
#define CTXRL_ENVS_REGISTRY_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "envs/env.h"

namespace ctxrl::envs {

// Builds a fresh environment under its default context. May fail (e.g. a MuJoCo model that
// does not load); the error is passed on by MakeEnv.
using EnvFactory = std::function<absl::StatusOr<std::unique_ptr<Env>>()>;

// Adds `factory` under `name`. InvalidArgument for an empty name or a null factory,
// AlreadyExists if `name` is taken.
absl::Status RegisterEnv(absl::string_view name, EnvFactory factory);

// A new instance of the environment registered as `name`, under its default context.
// NotFound naming `name` and listing the known names if nothing is registered under it;
// otherwise whatever the factory returns (a null env from a factory is Internal).
absl::StatusOr<std::unique_ptr<Env>> MakeEnv(absl::string_view name);

// The registered names, sorted.
std::vector<std::string> RegisteredNames();

// Registers on construction; aborts (CTXRL_CHECK) if RegisterEnv fails, since a duplicate or
// empty name is a programming error. Use through CTXRL_REGISTER_ENV.
class EnvRegistrar {
 public:
  EnvRegistrar(absl::string_view name, EnvFactory factory);
};

}  // namespace ctxrl::envs

#define CTXRL_INTERNAL_ENV_CONCAT_INNER(a, b) a##b
#define CTXRL_INTERNAL_ENV_CONCAT(a, b) CTXRL_INTERNAL_ENV_CONCAT_INNER(a, b)

// Registers `factory` (callable as EnvFactory) under the string `name` at static init. Use at
// namespace scope in a .cc file of an `alwayslink = 1` library.
#define CTXRL_REGISTER_ENV(name, factory)                             \
  static const ::ctxrl::envs::EnvRegistrar CTXRL_INTERNAL_ENV_CONCAT( \
      ctxrl_env_registrar_, __COUNTER__)((name), (factory))

#endif  // CTXRL_ENVS_REGISTRY_H_
