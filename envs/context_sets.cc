#include "envs/context_sets.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"

namespace ctxrl::envs {
namespace {

constexpr int kValuesPerSet = 50;

struct EnvRanges {
  const char* env;
  std::vector<ContextRange> ranges;
};

// DMASH `dmash/contexts/context.py::CONTEXT_DEFAULTS`; defaults of listed and ODE parameters are
// the env constructors' (the ODE reference env defaults to parameter_0 = 1, parameter_1 = 0)
const std::vector<EnvRanges>& AllRanges() {
  static const auto* all = new std::vector<EnvRanges>{
      {"ball_in_cup",
       {{"gravity", 9.81, 8.0, 12.0, 1.0, 20.0, {}}, {"distance", 0.3, 0.24, 0.36, 0.1, 0.5, {}}}},
      {"cartpole",
       {{"length", 0.5, 0.3, 0.85, 0.1, 2.0, {}},
        {"action_factor", 1.0, 0.0, 0.0, 0.0, 0.0, {-1.0, 1.0}}}},
      // the later release's morphology ranges (`dmash/contexts/context.py`), as for the reachers
      {"cheetah_run",
       {{"length", 1.0, 0.8, 1.2, 0.4, 1.6, {}},
        {"action_factor", 1.0, 0.0, 0.0, 0.0, 0.0, {-1.0, 1.0}}}},
      {"di",
       {{"mass", 1.0, 0.5, 1.5, 0.1, 2.0, {}},
        {"action_factor", 1.0, 0.0, 0.0, 0.0, 0.0, {-1.0, 1.0}}}},
      {"di_friction",
       {{"mass", 1.0, 0.5, 1.5, 0.1, 2.0, {}}, {"friction", 1.0, 0.5, 1.5, 0.1, 2.0, {}}}},
      // the later release's Gymnasium hopper: walker's ranges, as for walker2d
      {"hopper",
       {{"gravity", 9.81, 4.91, 14.71, 0.98, 19.62, {}},
        {"actuator_strength", 1.0, 0.5, 1.5, 0.1, 2.0, {}}}},
      {"ode", {{"c0", 1.0, -5.0, 5.0, -10.0, 10.0, {}}, {"c1", 0.0, -5.0, 5.0, -10.0, 10.0, {}}}},
      // the later release's morphology ranges (`dmash/contexts/context.py`), the same for both
      // reacher variants
      {"reacher_easy",
       {{"length", 1.0, 0.8, 1.2, 0.4, 1.6, {}},
        {"action_factor", 1.0, 0.0, 0.0, 0.0, 0.0, {-1.0, 1.0}}}},
      {"reacher_hard",
       {{"length", 1.0, 0.8, 1.2, 0.4, 1.6, {}},
        {"action_factor", 1.0, 0.0, 0.0, 0.0, 0.0, {-1.0, 1.0}}}},
      {"walker",
       {{"gravity", 9.81, 4.91, 14.71, 0.98, 19.62, {}},
        {"actuator_strength", 1.0, 0.5, 1.5, 0.1, 2.0, {}}}},
      // the later release's Gymnasium walker: walker's ranges
      {"walker2d",
       {{"gravity", 9.81, 4.91, 14.71, 0.98, 19.62, {}},
        {"actuator_strength", 1.0, 0.5, 1.5, 0.1, 2.0, {}}}},
  };
  return *all;
}

std::vector<double> Rounded(std::vector<double> values) {
  for (double& v : values) v = numpy::Round4(v);
  return values;
}

}  // namespace

namespace numpy {

// This file is compiled with -ffp-contract=off: an FMA in i * step + start would change
// last bits and so, at a rounding tie, the 4th decimal.
std::vector<double> Linspace(double start, double stop, int num) {
  CTXRL_CHECK_GE(num, 1) << "Linspace num";
  std::vector<double> y(static_cast<size_t>(num));
  if (num == 1) {
    y[0] = start;
    return y;
  }
  const double div = num - 1;
  const double delta = stop - start;
  const double step = delta / div;
  for (int i = 0; i < num; ++i) {
    // numpy: y = arange * step (or arange / div * delta when step == 0), then y += start
    const double scaled = step == 0.0 ? i / div * delta : i * step;
    y[static_cast<size_t>(i)] = scaled + start;
  }
  y.back() = stop;
  return y;
}

double Round4(double x) { return std::nearbyint(x * 10000.0) / 10000.0; }

std::vector<int> EquidistantIndices(int size, int num) {
  CTXRL_CHECK_GE(size, 1) << "EquidistantIndices size";
  const std::vector<double> points = Linspace(0.0, size - 1, num);
  std::vector<int> indices;
  indices.reserve(points.size());
  for (double p : points) indices.push_back(static_cast<int>(p));  // astype(int) truncates
  return indices;
}

}  // namespace numpy

const char* ContextSetKindName(ContextSetKind kind) {
  switch (kind) {
    case ContextSetKind::kTrain:
      return "train";
    case ContextSetKind::kEvalIn:
      return "eval_in";
    case ContextSetKind::kEvalOut:
      return "eval_out";
  }
  return "unknown";
}

absl::StatusOr<ContextSetKind> ParseContextSetKind(absl::string_view name) {
  for (ContextSetKind kind : kAllContextSetKinds) {
    if (name == ContextSetKindName(kind)) return kind;
  }
  return absl::InvalidArgumentError(
      absl::StrCat("unknown context set '", name, "'; known: train, eval_in, eval_out"));
}

std::vector<std::string> ContextSetEnvNames() {
  std::vector<std::string> names;
  for (const EnvRanges& entry : AllRanges()) names.emplace_back(entry.env);
  return names;
}

bool IsMujocoEnv(absl::string_view env) {
  return env == "ball_in_cup" || env == "cartpole" || env == "walker" || env == "reacher_easy" ||
         env == "reacher_hard" || env == "cheetah_run" || env == "walker2d" || env == "hopper";
}

absl::StatusOr<std::vector<ContextRange>> ContextRanges(absl::string_view env) {
  for (const EnvRanges& entry : AllRanges()) {
    if (env == entry.env) return entry.ranges;
  }
  return absl::NotFoundError(absl::StrCat("no context sets for environment '", env,
                                          "'; known: ", absl::StrJoin(ContextSetEnvNames(), ", ")));
}

std::vector<double> ContextVector(const std::vector<ContextRange>& ranges, const Context& context) {
  std::vector<double> values;
  values.reserve(ranges.size());
  for (const ContextRange& range : ranges) {
    values.push_back(context.Get(range.name, range.default_value));
  }
  return values;
}

std::vector<double> ContextSetValues(const ContextRange& range, ContextSetKind kind) {
  if (!range.listed_values.empty()) return range.listed_values;
  const double lo = range.train_min, hi = range.train_max;
  const double margin = std::abs(hi - lo) * 0.01;
  switch (kind) {
    case ContextSetKind::kTrain:
      return Rounded(numpy::Linspace(lo, hi, kValuesPerSet));
    case ContextSetKind::kEvalIn:
      return Rounded(numpy::Linspace(lo + margin, hi - margin, kValuesPerSet));
    case ContextSetKind::kEvalOut: {
      std::vector<double> values =
          Rounded(numpy::Linspace(range.out_min, lo - margin, kValuesPerSet / 2));
      const std::vector<double> above =
          Rounded(numpy::Linspace(hi + margin, range.out_max, kValuesPerSet / 2));
      values.insert(values.end(), above.begin(), above.end());
      return values;
    }
  }
  return {};
}

absl::StatusOr<std::vector<Context>> MakeContextSet(absl::string_view env, ContextSetKind kind,
                                                    int num_instances) {
  if (num_instances < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("num_instances = ", num_instances, " for context set; expected >= 1"));
  }
  absl::StatusOr<std::vector<ContextRange>> ranges = ContextRanges(env);
  if (!ranges.ok()) return ranges.status();

  // the Cartesian product, in itertools.product order
  std::vector<std::vector<double>> mesh = {{}};
  for (const ContextRange& range : *ranges) {
    std::vector<std::vector<double>> next;
    for (const std::vector<double>& prefix : mesh) {
      for (double v : ContextSetValues(range, kind)) {
        next.push_back(prefix);
        next.back().push_back(v);
      }
    }
    mesh = std::move(next);
  }
  std::sort(mesh.begin(), mesh.end());  // lexicographic, as sorted() on the value lists

  const int size = static_cast<int>(mesh.size());
  std::vector<int> picks;
  if (size < num_instances) {
    // DMASH: repeat each element num_instances / size times, then the first remainder ones
    for (int i = 0; i < size; ++i) {
      for (int r = 0; r < num_instances / size; ++r) picks.push_back(i);
    }
    for (int i = 0; i < num_instances % size; ++i) picks.push_back(i);
  } else {
    picks = numpy::EquidistantIndices(size, num_instances);
  }

  std::vector<Context> contexts;
  contexts.reserve(picks.size());
  for (int pick : picks) {
    Context context;
    for (size_t p = 0; p < ranges->size(); ++p) {
      context.values.emplace_back((*ranges)[p].name, mesh[static_cast<size_t>(pick)][p]);
    }
    contexts.push_back(std::move(context));
  }
  return contexts;
}

}  // namespace ctxrl::envs
