#include "eval/oracle/double_integrator_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/status_macros.h"
#include "envs/double_integrator.h"
#include "eval/oracle/internal/convex_polygon.h"

namespace ctxrl::eval::oracle {
namespace {

using internal::ConvexPolygon;
using internal::HalfPlane;
using internal::Interval;
using internal::Mat2;

using envs::DoubleIntegrator;

constexpr double kPi = 3.14159265358979323846;
// rounding can move a state by ~1e-16 per step; a margin far above it keeps rewards exact
constexpr double kPlanRadius = DoubleIntegrator::kGoalThreshold - 1e-9;
// bisection steps on the box angle: its last bracket is ~1.5e-9 rad wide
constexpr int kAngleBisections = 30;

// One axis: p' = p + h v, v' = clamp(d v + b f, -1, 1).
struct Axis {
  double h = DoubleIntegrator::kDt;
  double d = 1.0;
  double b = 0.1;

  Mat2 map() const { return {1.0, h, 0.0, d}; }
  // The next velocities the force can reach from velocity v.
  Interval ReachableVelocity(double v) const {
    return {std::max(-1.0, d * v - b), std::min(1.0, d * v + b)};
  }
};

// The square |p| <= 1, |v| <= 1 that every state stays in.
const std::vector<HalfPlane>& SquarePlanes() {
  static const std::vector<HalfPlane> planes = {
      {{1.0, 0.0}, 1.0}, {{-1.0, 0.0}, 1.0}, {{0.0, 1.0}, 1.0}, {{0.0, -1.0}, 1.0}};
  return planes;
}

const ConvexPolygon& Square() {
  static const ConvexPolygon square = ConvexPolygon::Box(-1.0, 1.0, -1.0, 1.0);
  return square;
}

// The states one step from `from`: (p + h v, w) for every w the force reaches.
ConvexPolygon Post(const ConvexPolygon& from, const Axis& axis) {
  return from.Map(axis.map()).SweepVertically(axis.b).ClipAll(SquarePlanes());
}

// The states of `domain` from which some force leads into `target` in one step: (p, v) with
// (p + h v, d v) in target swept by +-b vertically (the velocity clip is part of target, which
// lies in |v| <= 1).
ConvexPolygon Pre(const ConvexPolygon& target, const ConvexPolygon& domain, const Axis& axis) {
  if (target.empty()) return ConvexPolygon();
  std::vector<HalfPlane> planes = target.SweepVertically(axis.b).HalfPlanes();
  for (HalfPlane& plane : planes) plane = internal::PullBack(plane, axis.map());
  return domain.ClipAll(planes);
}

bool SamePolygon(const ConvexPolygon& a, const ConvexPolygon& b) {
  if (a.vertices().size() != b.vertices().size()) return false;
  for (size_t i = 0; i < a.vertices().size(); ++i) {
    if (std::abs(a.vertices()[i].x - b.vertices()[i].x) > internal::kTolerance ||
        std::abs(a.vertices()[i].y - b.vertices()[i].y) > internal::kTolerance) {
      return false;
    }
  }
  return true;
}

// The viable sets of the strip |p| <= a: entry k holds the states from which the axis can keep
// |p| <= a for k more steps. Stops early at the fixed point (or at the empty set); StayAt
// reads the last entry for larger k.
std::vector<ConvexPolygon> StaySets(const Axis& axis, double a, int max_steps) {
  const ConvexPolygon strip = ConvexPolygon::Box(-a, a, -1.0, 1.0);
  std::vector<ConvexPolygon> sets = {strip};
  for (int k = 1; k <= max_steps; ++k) {
    ConvexPolygon next = Pre(sets.back(), strip, axis);
    if (SamePolygon(next, sets.back())) break;
    const bool empty = next.empty();
    sets.push_back(std::move(next));
    if (empty) break;
  }
  return sets;
}

const ConvexPolygon& StayAt(const std::vector<ConvexPolygon>& sets, int steps) {
  return sets[std::min<size_t>(static_cast<size_t>(steps), sets.size() - 1)];
}

// One axis of a planning problem: its forward reachable sets, extended on demand.
class AxisSearch {
 public:
  AxisSearch(const Axis& axis, double p, double v) : axis_(axis) {
    reach_.push_back(ConvexPolygon::Hull({{p, v}}));
  }

  const Axis& axis() const { return axis_; }

  const ConvexPolygon& Reach(int t) {
    while (static_cast<int>(reach_.size()) <= t) reach_.push_back(Post(reach_.back(), axis_));
    return reach_[static_cast<size_t>(t)];
  }

  // Whether some plan has |p| <= a at every step from `entry` to `horizon`.
  bool Feasible(double a, int entry, int horizon) {
    const ConvexPolygon& reach = Reach(entry);
    if (reach.empty()) return false;
    const std::vector<ConvexPolygon> stay = StaySets(axis_, a, horizon - entry);
    return reach.Intersects(StayAt(stay, horizon - entry));
  }

  // The distance from p = 0 to the positions reachable at step t.
  double ReachableDistance(int t) {
    const ConvexPolygon& reach = Reach(t);
    if (reach.empty()) return std::numeric_limits<double>::infinity();
    const Interval range = reach.XRange();
    if (range.lo <= 0.0 && range.hi >= 0.0) return 0.0;
    return std::min(std::abs(range.lo), std::abs(range.hi));
  }

 private:
  Axis axis_;
  std::vector<ConvexPolygon> reach_;
};

Axis AxisOf(const DoubleIntegratorModel& model) {
  Axis axis;
  axis.d = model.decay();
  axis.b = model.gain();
  return axis;
}

// The first step at which the goal is reachable at all, or -1 (a lower bound on any entry).
int FirstReachableStep(AxisSearch axes[2], int horizon) {
  for (int t = 1; t <= horizon; ++t) {
    const double dx = axes[0].ReachableDistance(t), dy = axes[1].ReachableDistance(t);
    if (dx * dx + dy * dy <= kPlanRadius * kPlanRadius) return t;
  }
  return -1;
}

// The box half-widths for which both axes can be inside from `entry` on, if any.
std::optional<std::pair<double, double>> FeasibleBox(AxisSearch axes[2], int entry, int horizon,
                                                     bool square_box) {
  const double r = kPlanRadius;
  auto x_ok = [&](double theta) { return axes[0].Feasible(r * std::cos(theta), entry, horizon); };
  auto y_ok = [&](double theta) { return axes[1].Feasible(r * std::sin(theta), entry, horizon); };
  if (square_box) {
    const double half_width = r * std::cos(kPi / 4);
    if (axes[0].Feasible(half_width, entry, horizon) &&
        axes[1].Feasible(half_width, entry, horizon)) {
      return std::make_pair(half_width, half_width);
    }
    return std::nullopt;
  }
  // x is feasible for theta in [0, theta_x], y for theta in [theta_y, pi / 2]: find theta_x,
  // then whether y fits there, then theta_y
  if (!x_ok(0.0)) return std::nullopt;
  double x_good = 0.0, x_bad = kPi / 2;
  if (x_ok(x_bad)) x_good = x_bad;
  for (int i = 0; i < kAngleBisections && x_good != x_bad; ++i) {
    const double mid = (x_good + x_bad) / 2;
    (x_ok(mid) ? x_good : x_bad) = mid;
  }
  if (!y_ok(x_good)) return std::nullopt;
  double y_good = x_good, y_bad = 0.0;
  if (y_ok(y_bad)) y_good = y_bad;
  for (int i = 0; i < kAngleBisections && y_good != y_bad; ++i) {
    const double mid = (y_good + y_bad) / 2;
    (y_ok(mid) ? y_good : y_bad) = mid;
  }
  // the middle of [theta_y, theta_x]: slack on both axes
  const double theta = (x_good + y_good) / 2;
  return std::make_pair(r * std::cos(theta), r * std::sin(theta));
}

}  // namespace

double DoubleIntegratorModel::decay() const {
  return 1.0 - DoubleIntegrator::kDt * friction / mass;
}

double DoubleIntegratorModel::gain() const { return DoubleIntegrator::kDt / mass; }

absl::StatusOr<DoubleIntegratorModel> DoubleIntegratorModelFor(const std::string& env,
                                                               const envs::Context& context) {
  if (env != "di" && env != "di_friction") {
    return absl::InvalidArgumentError(absl::StrCat(
        "the double-integrator oracle knows envs 'di' and 'di_friction', not '", env, "'"));
  }
  const bool friction = env == "di_friction";
  const DoubleIntegrator reference(friction ? DoubleIntegrator::Variant::kFriction
                                            : DoubleIntegrator::Variant::kFrictionless);
  CTXRL_ASSIGN_OR_RETURN(const envs::Context complete,
                         envs::CompleteContext(reference.spec(), context));
  DoubleIntegratorModel model;
  model.mass = complete.Get("mass", 1.0);
  model.friction = friction ? complete.Get("friction", 1.0) : 0.0;
  model.action_factor = friction ? 1.0 : complete.Get("action_factor", 1.0);
  if (std::abs(model.decay()) > 1.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("context ", complete.ToString(), " of '", env,
                     "': friction / mass = ", model.friction / model.mass,
                     " > 20, outside the oracle's model (|1 - dt friction / mass| <= 1)"));
  }
  return model;
}

struct DoubleIntegratorOracle::Plan {
  int horizon = 0;  // steps of the plan
  int entry = -1;   // the first step in the box, 1-based; -1: none
  int elapsed = 0;  // steps taken since the plan was made
  Axis axes[2];
  // approach[i][j]: states of axis i that can be in its box's viable kernel in j steps
  // (j = 0 .. entry - 1; [0] is that kernel)
  std::vector<ConvexPolygon> approach[2];
  // stay[i]: the viable sets of axis i's strip (StaySets)
  std::vector<ConvexPolygon> stay[2];
};

DoubleIntegratorOracle::DoubleIntegratorOracle(const DoubleIntegratorModel& model,
                                               DoubleIntegratorOracleOptions options)
    : model_(model), options_(options) {
  CTXRL_CHECK(model.mass > 0.0 && std::abs(model.decay()) <= 1.0)
      << "DoubleIntegratorOracle: mass " << model.mass << ", friction " << model.friction;
}

DoubleIntegratorOracle::~DoubleIntegratorOracle() = default;

std::string DoubleIntegratorOracle::name() const {
  return options_.square_box ? "di_reachability_planner_square_box" : "di_reachability_planner";
}

int DoubleIntegratorOracle::planned_entry() const { return plan_ ? plan_->entry : -1; }

absl::Status DoubleIntegratorOracle::Reset(absl::Span<const double> observation,
                                           int episode_steps) {
  if (observation.size() != 4 || episode_steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("DoubleIntegratorOracle::Reset: observation of size ", observation.size(),
                     " (want 4), episode_steps ", episode_steps, " (want >= 1)"));
  }
  replans_ = 0;
  steps_left_ = episode_steps;
  MakePlan(observation, episode_steps);
  return absl::OkStatus();
}

void DoubleIntegratorOracle::MakePlan(absl::Span<const double> observation, int steps) {
  plan_ = std::make_unique<Plan>();
  Plan& plan = *plan_;
  plan.horizon = steps;
  const Axis axis = AxisOf(model_);
  AxisSearch axes[2] = {AxisSearch(axis, observation[0], observation[2]),
                        AxisSearch(axis, observation[1], observation[3])};
  plan.axes[0] = plan.axes[1] = axis;

  // the smallest feasible entry, between the first reachable step and the horizon
  int lo = FirstReachableStep(axes, steps);
  if (lo < 0) return;
  int hi = steps;
  std::optional<std::pair<double, double>> box = FeasibleBox(axes, hi, steps, options_.square_box);
  if (!box.has_value()) return;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    std::optional<std::pair<double, double>> candidate =
        FeasibleBox(axes, mid, steps, options_.square_box);
    if (candidate.has_value()) {
      hi = mid;
      box = candidate;
    } else {
      lo = mid + 1;
    }
  }
  plan.entry = hi;
  const double half_widths[2] = {box->first, box->second};
  for (int i = 0; i < 2; ++i) {
    plan.stay[i] = StaySets(axis, half_widths[i], steps - plan.entry);
    plan.approach[i] = {StayAt(plan.stay[i], steps - plan.entry)};
    for (int j = 1; j < plan.entry; ++j) {
      plan.approach[i].push_back(Pre(plan.approach[i].back(), Square(), axis));
    }
  }
}

std::vector<double> DoubleIntegratorOracle::Act(absl::Span<const double> observation) {
  CTXRL_CHECK(plan_ != nullptr && steps_left_ > 0 && observation.size() == 4)
      << "DoubleIntegratorOracle::Act before Reset or past the episode's end";
  // the force of each axis that keeps it in the set of the next step; nullopt off the plan
  auto plan_forces = [&]() -> std::optional<std::vector<double>> {
    const Plan& plan = *plan_;
    if (plan.entry < 0 || plan.elapsed >= plan.horizon) return std::nullopt;
    const int next = plan.elapsed + 1;
    std::vector<double> forces(2);
    for (int i = 0; i < 2; ++i) {
      const Axis& axis = plan.axes[i];
      const double p = observation[static_cast<size_t>(i)];
      const double v = observation[static_cast<size_t>(2 + i)];
      const ConvexPolygon& target = next < plan.entry
                                        ? plan.approach[i][static_cast<size_t>(plan.entry - next)]
                                        : StayAt(plan.stay[i], plan.horizon - next);
      const std::optional<Interval> slice = target.VerticalSlice(p + axis.h * v);
      if (!slice.has_value()) return std::nullopt;
      const Interval reach = axis.ReachableVelocity(v);
      const double lo = std::max(slice->lo, reach.lo), hi = std::min(slice->hi, reach.hi);
      if (lo > hi + internal::kTolerance) return std::nullopt;
      const double w = std::clamp((lo + hi) / 2, reach.lo, reach.hi);
      forces[static_cast<size_t>(i)] = std::clamp((w - axis.d * v) / axis.b, -1.0, 1.0);
    }
    return forces;
  };
  std::optional<std::vector<double>> forces = plan_forces();
  if (!forces.has_value() && plan_->entry >= 0) {
    // off the plan (rounding): plan again from here
    ++replans_;
    MakePlan(observation, steps_left_);
    forces = plan_forces();
  }
  ++plan_->elapsed;
  --steps_left_;
  if (!forces.has_value()) return FallbackAction(observation);
  // the env multiplies by the action factor (+-1) before clipping
  return {(*forces)[0] * model_.action_factor, (*forces)[1] * model_.action_factor};
}

std::vector<double> DoubleIntegratorOracle::FallbackAction(
    absl::Span<const double> observation) const {
  // no plan enters the goal and stays: steer each axis towards the origin, a quarter of the
  // way per step
  const Axis axis = AxisOf(model_);
  std::vector<double> action(2);
  for (int i = 0; i < 2; ++i) {
    const double p = observation[static_cast<size_t>(i)];
    const double v = observation[static_cast<size_t>(2 + i)];
    const Interval reach = axis.ReachableVelocity(v);
    const double w = std::clamp(-(p + axis.h * v) / (4 * axis.h), reach.lo, reach.hi);
    action[static_cast<size_t>(i)] =
        std::clamp((w - axis.d * v) / axis.b, -1.0, 1.0) * model_.action_factor;
  }
  return action;
}

int DoubleIntegratorReturnUpperBound(const DoubleIntegratorModel& model,
                                     absl::Span<const double> observation, int steps) {
  CTXRL_CHECK(observation.size() == 4 && steps >= 0)
      << "DoubleIntegratorReturnUpperBound: observation of size " << observation.size()
      << ", steps " << steps;
  const Axis axis = AxisOf(model);
  AxisSearch axes[2] = {AxisSearch(axis, observation[0], observation[2]),
                        AxisSearch(axis, observation[1], observation[3])};
  const double r = DoubleIntegrator::kGoalThreshold;
  int reachable = 0;
  for (int t = 1; t <= steps; ++t) {
    const double dx = axes[0].ReachableDistance(t), dy = axes[1].ReachableDistance(t);
    if (dx * dx + dy * dy <= r * r) ++reachable;
  }
  return reachable;
}

}  // namespace ctxrl::eval::oracle
