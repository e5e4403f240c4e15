// File: eval/oracle/double_integrator_oracle.h
//
// The oracle of DI and DI-friction: a planner on the exact model of the context it is told
// (envs/double_integrator.h). Each axis moves on its own,
//   p' = p + h v,   v' = clamp(d v + b f, -1, 1),   h = 0.1 s, d = 1 - h friction / mass,
//   b = h / mass,   f = clamp(action * action_factor, -1, 1),
// and only the reward, 1 when ||p||_2 <= 0.1 after a step, couples the two axes. The planner
// maximises the return over the plans that enter the goal at some step T and are in it at
// every step from T to the episode's end (return H - T + 1 for H steps), by finding the
// smallest such T:
//
//  - The states one axis can be in after t steps form a convex polygon in (p, v): the
//    dynamics are linear and the force and velocity bounds are intervals (the velocity clip
//    only cuts the reachable interval of v' = d v + b f at +-1, for |d| <= 1). So do the states
//    from which the axis can keep |p| <= a for k more steps (the viable kernel of the strip,
//    computed backwards). Both are computed exactly with convex polygons
//    (eval/oracle/internal/convex_polygon.h), to a rounding slack of 1e-12.
//  - The disc ||p|| <= r is replaced by a box |px| <= r cos(theta), |py| <= r sin(theta)
//    inscribed in it; for a given box the axes are independent, so the box is feasible from T
//    on if each axis's reachable set at T meets its viable kernel for the H - T steps left.
//    The planner searches T (bisection: feasibility is monotone in T) and, for each T, theta
//    (bisection on each axis's feasible range of theta), and keeps the middle of the feasible
//    range of theta for slack.
//  - It then acts by the sets: at each step, of the next velocities the force can reach, it
//    takes the middle of those that keep the axis in the set of the next step (the states that
//    can still enter the box at T, then the viable kernel). If the state ever leaves the plan
//    (it cannot, up to rounding) it plans again from there.
//
// So the return is the best one over box-shaped "enter and stay" plans, exactly for the
// discrete system; docs/oracle.md compares it with simpler laws and with a reachability upper
// bound (DoubleIntegratorReturnUpperBound) that no controller can beat. Plans consider
// trajectories that stay inside the square [-1, 1]^2 (the position clip never acts; touching a
// wall needs a move away from the goal first). The planning radius is 0.1 - 1e-9, so that
// rounding never costs a reward.
#ifndef CTXRL_EVAL_ORACLE_DOUBLE_INTEGRATOR_ORACLE_H_
#define CTXRL_EVAL_ORACLE_DOUBLE_INTEGRATOR_ORACLE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "eval/oracle/controller.h"

namespace ctxrl::eval::oracle {

// The known physics of one DI / DI-friction context.
struct DoubleIntegratorModel {
  double mass = 1.0;           // kg, > 0
  double friction = 0.0;       // >= 0 (0 for "di")
  double action_factor = 1.0;  // -1 or +1 (+1 for "di_friction")

  // d and b of the file comment: v' = decay() v + gain() f before the velocity clip.
  double decay() const;
  double gain() const;
};

// The model of `context` in env `env` ("di" or "di_friction"). InvalidArgument for another
// env, for a context the env rejects (envs::CompleteContext's message), or when
// |decay()| > 1 (friction > 20 mass: the velocity then overshoots its own clip, and the
// reachable sets are no longer convex; no context set comes near it).
absl::StatusOr<DoubleIntegratorModel> DoubleIntegratorModelFor(const std::string& env,
                                                               const envs::Context& context);

struct DoubleIntegratorOracleOptions {
  // Fix the box to the square theta = 45 degrees instead of searching theta (an alternative
  // for docs/oracle.md).
  bool square_box = false;
};

class DoubleIntegratorOracle : public Controller {
 public:
  explicit DoubleIntegratorOracle(const DoubleIntegratorModel& model,
                                  DoubleIntegratorOracleOptions options = {});
  ~DoubleIntegratorOracle() override;

  // "di_reachability_planner" ("di_reachability_planner_square_box" with square_box).
  std::string name() const override;
  // Plans from `observation` [px, py, vx, vy] for `episode_steps` steps. InvalidArgument for
  // another size or episode_steps < 1.
  absl::Status Reset(absl::Span<const double> observation, int episode_steps) override;
  // [Fx, Fy] in [-1, 1], as the env reads it (the action factor already undone).
  std::vector<double> Act(absl::Span<const double> observation) override;

  // The step (1-based) from which the current plan is in the goal to the end: its return is
  // episode_steps - entry + 1 (counted from the last (re)plan). -1 when no plan enters the
  // goal and stays (then the controller steers towards the origin).
  int planned_entry() const;
  // Times the controller planned again after leaving its plan (0 unless rounding misleads it).
  int replans() const { return replans_; }

 private:
  struct Plan;

  // Replaces plan_ by the plan from `observation` for `steps` steps (entry -1 if none).
  void MakePlan(absl::Span<const double> observation, int steps);
  std::vector<double> FallbackAction(absl::Span<const double> observation) const;

  DoubleIntegratorModel model_;
  DoubleIntegratorOracleOptions options_;
  std::unique_ptr<Plan> plan_;
  int steps_left_ = 0;
  int replans_ = 0;
};

// An upper bound on the return of any controller from state `observation` [px, py, vx, vy]
// over `steps` steps: the number of steps t in 1..steps at which some action sequence puts p in
// the goal (||p|| <= 0.1), from the exact reachable sets of the two axes (their product is the
// reachable set of the whole state). Over trajectories that stay inside the square, as the
// planner's. REQUIRES: observation.size() == 4, steps >= 0.
int DoubleIntegratorReturnUpperBound(const DoubleIntegratorModel& model,
                                     absl::Span<const double> observation, int steps);

}  // namespace ctxrl::eval::oracle

#endif  // CTXRL_EVAL_ORACLE_DOUBLE_INTEGRATOR_ORACLE_H_
