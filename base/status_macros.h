// File: base/status_macros.h
//
// Early-return helpers for absl::Status / absl::StatusOr<T> (abseil 20220623 has none).
//
//   CTXRL_RETURN_IF_ERROR(ValidateSacConfig(config));
//   CTXRL_ASSIGN_OR_RETURN(SacConfig config, ParseTextProto<SacConfig>(text));
//   CTXRL_ASSIGN_OR_RETURN(auto env, MakeEnv(name));
#ifndef CTXRL_BASE_STATUS_MACROS_H_
#define CTXRL_BASE_STATUS_MACROS_H_

#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define CTXRL_RETURN_IF_ERROR(expr)                       \
  do {                                                    \
    ::absl::Status ctxrl_status_ = (expr);                \
    if (!ctxrl_status_.ok()) return ctxrl_status_;        \
  } while (false)

#define CTXRL_INTERNAL_CONCAT_INNER(a, b) a##b
#define CTXRL_INTERNAL_CONCAT(a, b) CTXRL_INTERNAL_CONCAT_INNER(a, b)

#define CTXRL_INTERNAL_ASSIGN_OR_RETURN(statusor, lhs, rexpr) \
  auto statusor = (rexpr);                                    \
  if (!statusor.ok()) return std::move(statusor).status();    \
  lhs = std::move(statusor).value()

// `lhs` may be a declaration (`auto x`, `Foo x`) or an existing variable.
#define CTXRL_ASSIGN_OR_RETURN(lhs, rexpr) \
  CTXRL_INTERNAL_ASSIGN_OR_RETURN(CTXRL_INTERNAL_CONCAT(ctxrl_statusor_, __LINE__), lhs, rexpr)

#endif  // CTXRL_BASE_STATUS_MACROS_H_
