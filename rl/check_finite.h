// File: rl/check_finite.h
//
// The error a learner returns when a loss (or a gradient norm) stops being finite, so that the
// run ends with a message naming what broke and when, before the step is applied.
#ifndef CTXRL_RL_CHECK_FINITE_H_
#define CTXRL_RL_CHECK_FINITE_H_

#include <cmath>
#include <cstdint>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace ctxrl::rl {

// OK for a finite `value`; else InternalError "<what> is <value> at update <update>", e.g.
// "critic loss is nan at update 12".
inline absl::Status CheckFinite(absl::string_view what, double value, int64_t update) {
  if (std::isfinite(value)) return absl::OkStatus();
  return absl::InternalError(absl::StrCat(what, " is ", value, " at update ", update));
}

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_CHECK_FINITE_H_
