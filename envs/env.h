// File: envs/env.h
//
// The contextual environment interface. An environment is a family of MDPs indexed by a
// context (named physical parameters such as `mass` or `gravity`); `Reset` starts an episode
// under one context and `Step` advances it, with Gymnasium's terminated/truncated semantics
// folded into dm_env's TimeStep (`discount` is 0 at a true terminal state and 1 when the time
// limit cut the episode, so learners bootstrap through truncation with no extra flag).
//
// Environments depend on nothing of ctxrl but base/: observations and actions are plain
// double vectors.
#ifndef CTXRL_ENVS_ENV_H_
#define CTXRL_ENVS_ENV_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace ctxrl::envs {

// One context parameter: its name, its default value and the physical domain of values the
// environment accepts (e.g. mass in (0, inf)). `allowed_values`, when non-empty, lists the only
// admissible values (the actuator factor is -1 or +1).
struct ContextParameter {
  std::string name;
  double default_value = 0.0;
  double min_value = 0.0;  // inclusive unless min_exclusive
  double max_value = 0.0;  // inclusive
  bool min_exclusive = false;
  std::vector<double> allowed_values;
};

// A context: values for some or all of an environment's parameters, by name. Parameters not
// named keep their default.
struct Context {
  std::vector<std::pair<std::string, double>> values;

  // The value of `name`, or `fallback` if the context does not set it.
  double Get(const std::string& name, double fallback) const;
  // "mass=0.5,action_factor=-1", each value in the shortest form that ParseContext reads back
  // exactly.
  std::string ToString() const;
};

// Parses "mass=0.5,action_factor=-1". InvalidArgument on malformed text.
absl::StatusOr<Context> ParseContext(const std::string& text);

struct EnvSpec;

// Checks `context` against `spec`'s parameters: InvalidArgument naming the key and the allowed
// range (or the known keys) for an unknown key, a key given twice, a non-finite value or one
// outside the domain.
absl::Status ValidateContext(const EnvSpec& spec, const Context& context);

// Validates `context` and returns it completed: every parameter of `spec`, in spec order, with
// the default value for those `context` does not name. The errors of ValidateContext.
absl::StatusOr<Context> CompleteContext(const EnvSpec& spec, const Context& context);

struct BoundedSpec {
  int dim = 0;
  std::vector<double> minimum;  // [dim]; -inf where unbounded
  std::vector<double> maximum;  // [dim]; +inf where unbounded
};

struct EnvSpec {
  std::string name;
  BoundedSpec observation;
  BoundedSpec action;
  int max_episode_steps = 0;  // time limit in control steps
  // The varied context parameters, in the paper's Table 1 order (the order of the explicit
  // context vector for context-aware methods).
  std::vector<ContextParameter> context_parameters;
};

// Checks an action against `spec.action`: InvalidArgument naming the sizes for a wrong-sized
// action, or the index and value for a NaN or infinite element. Finite out-of-bounds values
// pass (environments clip them with ClipToBounds).
absl::Status ValidateAction(const EnvSpec& spec, absl::Span<const double> action);

// out[i] = clamp(values[i], bounds.minimum[i], bounds.maximum[i]).
// REQUIRES: values.size() == out.size() == bounds.dim.
void ClipToBounds(const BoundedSpec& bounds, absl::Span<const double> values,
                  absl::Span<double> out);

enum class StepType { kFirst, kMid, kLast };

// "first", "mid", "last".
const char* StepTypeName(StepType type);

// What the agent sees after Reset or Step.
struct TimeStep {
  StepType type = StepType::kFirst;
  double reward = 0.0;
  // 0 at a true terminal state, 1 otherwise (including time-limit truncation).
  double discount = 1.0;
  bool terminated = false;          // the MDP reached a terminal state
  bool truncated = false;           // the time limit ended the episode
  std::vector<double> observation;  // [spec().observation.dim]

  bool last() const { return type == StepType::kLast; }
};

class Env {
 public:
  virtual ~Env() = default;

  virtual const EnvSpec& spec() const = 0;

  // Sets the context used from the next Reset on; parameters `context` does not name take
  // their default. InvalidArgument naming the key and the allowed range for an unknown key or
  // a value outside the parameter's domain; the previous context is kept then.
  virtual absl::Status SetContext(const Context& context) = 0;
  // The current context, completed (CompleteContext): every parameter, in spec order.
  virtual const Context& context() const = 0;

  // Starts an episode under the current context. The same context and seed give the same
  // episode.
  virtual absl::StatusOr<TimeStep> Reset(uint64_t seed) = 0;

  // Advances one control step. InvalidArgument for a wrong-sized or non-finite action (finite
  // out-of-bounds actions are clipped to the action spec); FailedPrecondition before Reset or
  // after a kLast step; Internal if the simulator flagged a bad state.
  virtual absl::StatusOr<TimeStep> Step(absl::Span<const double> action) = 0;
};

}  // namespace ctxrl::envs

#endif  // CTXRL_ENVS_ENV_H_
