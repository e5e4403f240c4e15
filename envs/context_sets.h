// File: envs/context_sets.h
//
// The paper's context sets (Table 1): for each of the six envs, a training set and the two
// evaluation sets (interpolation "eval_in", extrapolation "eval_out"), 20 instances each,
// built by DMASH's deterministic rule (`dmash/contexts/context.py`,
// docs/protocol.md); and the same for the reacher and cheetah envs of the authors' later
// release (length x action_factor) and its Gymnasium walker2d and hopper (walker's gravity x
// actuator_strength). Pure data: defined here by env name, so the MuJoCo envs'
// sets need no MuJoCo.
//
// Per continuous parameter with training range [lo, hi], extrapolation range [out_lo, out_hi]
// and margin m = 0.01 * (hi - lo):
//   train    values: linspace(lo, hi, 50), rounded to 4 decimals
//   eval_in  values: linspace(lo + m, hi - m, 50), rounded
//   eval_out values: linspace(out_lo, lo - m, 25) ++ linspace(hi + m, out_hi, 25), rounded
// A listed parameter (action_factor) keeps its list {-1, 1} in every set. The instances are the
// Cartesian product of the value lists, sorted lexicographically (in Table 1 order), from which
// `num_instances` are picked at linspace(0, size - 1, num_instances) truncated to integers.
//
// Rounding is numpy's: rint(x * 1e4) / 1e4 on the binary double (round half to even of the
// product, not of the decimal value), and linspace is numpy's start + i * step with the last
// point set to stop, so the values are those the reference computes, bit for bit.
//
// Ranges are the reference code's, which differ from the paper's Table 1 for walker gravity:
// the code uses [4.91, 14.71] / [0.98, 19.62] (0.5 g .. 1.5 g and 0.1 g .. 2 g for
// g = 9.81), the table prints [4.9, 14.7] / [1.0, 19.6].
#ifndef CTXRL_ENVS_CONTEXT_SETS_H_
#define CTXRL_ENVS_CONTEXT_SETS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "envs/env.h"

namespace ctxrl::envs {

enum class ContextSetKind { kTrain = 0, kEvalIn = 1, kEvalOut = 2 };

inline constexpr ContextSetKind kAllContextSetKinds[] = {
    ContextSetKind::kTrain, ContextSetKind::kEvalIn, ContextSetKind::kEvalOut};

// "train", "eval_in", "eval_out".
const char* ContextSetKindName(ContextSetKind kind);
// The inverse of ContextSetKindName; InvalidArgument naming `name` and the three names.
absl::StatusOr<ContextSetKind> ParseContextSetKind(absl::string_view name);

// One varied parameter of an env, as in DMASH's CONTEXT_DEFAULTS.
struct ContextRange {
  std::string name;
  double default_value = 0.0;
  double train_min = 0.0;  // the training range [train_min, train_max]
  double train_max = 0.0;
  double out_min = 0.0;  // the extrapolation range [out_min, out_max] (it contains the above)
  double out_max = 0.0;
  // Non-empty for a listed parameter: its values, used as is by every set (ranges unused).
  std::vector<double> listed_values;
};

// The envs that have context sets: "ball_in_cup", "cartpole", "cheetah_run", "di",
// "di_friction", "hopper", "ode", "reacher_easy", "reacher_hard", "walker", "walker2d" (in this
// order).
std::vector<std::string> ContextSetEnvNames();

// Whether `env` is one of the MuJoCo tasks, "ball_in_cup", "cartpole", "walker", "reacher_easy",
// "reacher_hard", "cheetah_run" (dm_control), "walker2d" and "hopper" (Gymnasium): long episodes
// (the paper's context window of 128, Table 3; the later release uses 128 for its new envs too)
// on simulator instances that are costly to run many of at once.
bool IsMujocoEnv(absl::string_view env);

// The varied parameters of `env`, in Table 1 order. NotFound naming `env` and the known names.
absl::StatusOr<std::vector<ContextRange>> ContextRanges(absl::string_view env);

// The explicit context of `context`: the value of each parameter of `ranges`, in order, one the
// context does not name taking its range's default (what context-aware methods read).
std::vector<double> ContextVector(const std::vector<ContextRange>& ranges, const Context& context);

// The sorted value list of one parameter in a set (50 values for a continuous parameter, the
// list itself for a listed one).
std::vector<double> ContextSetValues(const ContextRange& range, ContextSetKind kind);

// The `num_instances` contexts of a set, each naming every parameter of ContextRanges(env) in
// that order. NotFound for an unknown env; InvalidArgument if num_instances < 1. When the
// product has fewer than num_instances elements, DMASH's rule repeats them in order.
absl::StatusOr<std::vector<Context>> MakeContextSet(absl::string_view env, ContextSetKind kind,
                                                    int num_instances = 20);

// numpy-compatible building blocks, exposed for tests.
namespace numpy {

// np.linspace(start, stop, num): start + i * ((stop - start) / (num - 1)), last = stop.
// REQUIRES: num >= 1.
std::vector<double> Linspace(double start, double stop, int num);
// np.round(x, 4): rint(x * 10000) / 10000 with ties to even.
double Round4(double x);
// np.linspace(0, size - 1, num, dtype=int): truncated towards zero. REQUIRES: size, num >= 1.
std::vector<int> EquidistantIndices(int size, int num);

}  // namespace numpy
}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_CONTEXT_SETS_H_
