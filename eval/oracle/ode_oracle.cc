#include "eval/oracle/ode_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/status_macros.h"
#include "envs/ode.h"

namespace ctxrl::eval::oracle {
namespace {

// enough halvings to reach the last bit of s in [0, 1]
constexpr int kBisections = 64;

// The a0 values where c0 a0 + c1 a0^2 may be extreme on [-1, 1]: the ends and the vertex.
std::vector<double> CandidateA0(const OdeModel& model) {
  std::vector<double> candidates = {-1.0, 1.0};
  if (model.c1 != 0.0) {
    const double vertex = -model.c0 / (2.0 * model.c1);
    if (std::abs(vertex) <= 1.0) candidates.push_back(vertex);
  }
  return candidates;
}

// The action with the largest (sign = +1) or smallest (sign = -1) rate.
std::vector<double> ExtremeAction(const OdeModel& model, double sign) {
  // -c1 a1^2 is largest at a1 = 0 for c1 >= 0, at |a1| = 1 otherwise (and the reverse)
  const double a1 = sign * model.c1 >= 0.0 ? 0.0 : 1.0;
  double best_a0 = 0.0, best = -std::numeric_limits<double>::infinity();
  for (double a0 : CandidateA0(model)) {
    const double value = sign * model.Rate(a0, a1);
    if (value > best) {
      best = value;
      best_a0 = a0;
    }
  }
  return {best_a0, a1};
}

}  // namespace

double OdeModel::Rate(double a0, double a1) const {
  return c0 * a0 + c1 * (a0 * a0 - a1 * a1);  // envs/ode.cc's expression
}

double OdeModel::MinRate() const {
  const std::vector<double> a = ExtremeAction(*this, -1.0);
  return std::min(0.0, Rate(a[0], a[1]));
}

double OdeModel::MaxRate() const {
  const std::vector<double> a = ExtremeAction(*this, 1.0);
  return std::max(0.0, Rate(a[0], a[1]));
}

std::vector<double> OdeModel::ActionFor(double rate) const {
  CTXRL_CHECK(rate >= MinRate() && rate <= MaxRate())
      << "OdeModel::ActionFor(" << rate << ") outside [" << MinRate() << ", " << MaxRate()
      << "] for c0 " << c0 << ", c1 " << c1;
  if (rate == 0.0) return {0.0, 0.0};
  const std::vector<double> extreme = ExtremeAction(*this, rate > 0.0 ? 1.0 : -1.0);
  const double sign = rate > 0.0 ? 1.0 : -1.0;
  // sign * (Rate(s * extreme) - rate) is < 0 at s = 0 and >= 0 at s = 1
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = (lo + hi) / 2;
    (sign * (Rate(mid * extreme[0], mid * extreme[1]) - rate) >= 0.0 ? hi : lo) = mid;
  }
  return {hi * extreme[0], hi * extreme[1]};
}

absl::StatusOr<OdeModel> OdeModelFor(const std::string& env, const envs::Context& context) {
  if (env != "ode") {
    return absl::InvalidArgumentError(
        absl::StrCat("the ODE oracle knows env 'ode', not '", env, "'"));
  }
  const envs::Ode reference;
  CTXRL_ASSIGN_OR_RETURN(const envs::Context complete,
                         envs::CompleteContext(reference.spec(), context));
  OdeModel model;
  model.c0 = complete.Get("c0", 1.0);
  model.c1 = complete.Get("c1", 0.0);
  return model;
}

std::string OdeOracle::name() const { return "ode_greedy_exact"; }

absl::Status OdeOracle::Reset(absl::Span<const double> observation, int episode_steps) {
  if (observation.size() != 1 || episode_steps < 1) {
    return absl::InvalidArgumentError(absl::StrCat("OdeOracle::Reset: observation of size ",
                                                   observation.size(), " (want 1), episode_steps ",
                                                   episode_steps, " (want >= 1)"));
  }
  return absl::OkStatus();
}

std::vector<double> OdeOracle::Act(absl::Span<const double> observation) {
  CTXRL_CHECK(observation.size() == 1)
      << "OdeOracle::Act: observation of size " << observation.size();
  // greedy: the rate that lands on 0, or the fastest one towards it
  const double rate =
      std::clamp(-observation[0] / envs::Ode::kDt, model_.MinRate(), model_.MaxRate());
  return model_.ActionFor(rate);
}

}  // namespace ctxrl::eval::oracle
