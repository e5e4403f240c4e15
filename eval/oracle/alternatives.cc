#include "eval/oracle/alternatives.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/double_integrator.h"
#include "envs/ode.h"

namespace ctxrl::eval::oracle {
namespace {

absl::Status CheckReset(absl::string_view who, absl::Span<const double> observation,
                        size_t observation_dim, int episode_steps) {
  if (observation.size() != observation_dim || episode_steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(who, "::Reset: observation of size ", observation.size(), " (want ",
                     observation_dim, "), episode_steps ", episode_steps, " (want >= 1)"));
  }
  return absl::OkStatus();
}

constexpr double kDt = envs::DoubleIntegrator::kDt;

// The reachable next velocity of a DI axis closest to `target`.
double ReachableVelocityNear(const DoubleIntegratorModel& model, double v, double target) {
  const double d = model.decay(), b = model.gain();
  return std::clamp(target, std::max(-1.0, d * v - b), std::min(1.0, d * v + b));
}

// The displacement of a DI axis that moves with velocity w next and then brakes as hard as it
// can until it rests (each step's velocity the reachable one nearest 0).
double StoppingDistance(const DoubleIntegratorModel& model, double w) {
  double distance = 0.0;
  for (int k = 0; k < 1000 && w != 0.0; ++k) {
    distance += kDt * w;
    w = ReachableVelocityNear(model, w, 0.0);
  }
  return distance;
}

}  // namespace

absl::Status ZeroController::Reset(absl::Span<const double> observation, int episode_steps) {
  if (episode_steps < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("ZeroController::Reset: episode_steps ", episode_steps, " (want >= 1)"));
  }
  return absl::OkStatus();
}

std::vector<double> ZeroController::Act(absl::Span<const double> observation) {
  return std::vector<double>(static_cast<size_t>(action_dim_), 0.0);
}

DoubleIntegratorPdController::DoubleIntegratorPdController(const DoubleIntegratorModel& model,
                                                           double kp, double kd)
    : model_(model), kp_(kp), kd_(kd) {
  CTXRL_CHECK(std::isfinite(kp) && std::isfinite(kd)) << "PD gains " << kp << ", " << kd;
}

std::string DoubleIntegratorPdController::name() const {
  return absl::StrFormat("di_pd(kp=%g,kd=%g)", kp_, kd_);
}

absl::Status DoubleIntegratorPdController::Reset(absl::Span<const double> observation,
                                                 int episode_steps) {
  return CheckReset("DoubleIntegratorPdController", observation, 4, episode_steps);
}

std::vector<double> DoubleIntegratorPdController::Act(absl::Span<const double> observation) {
  std::vector<double> action(2);
  for (size_t i = 0; i < 2; ++i) {
    const double force =
        std::clamp(model_.mass * (-kp_ * observation[i] - kd_ * observation[2 + i]), -1.0, 1.0);
    action[i] = force * model_.action_factor;
  }
  return action;
}

absl::Status DoubleIntegratorBangBangController::Reset(absl::Span<const double> observation,
                                                       int episode_steps) {
  return CheckReset("DoubleIntegratorBangBangController", observation, 4, episode_steps);
}

std::vector<double> DoubleIntegratorBangBangController::Act(absl::Span<const double> observation) {
  const double d = model_.decay(), b = model_.gain();
  std::vector<double> action(2);
  for (size_t i = 0; i < 2; ++i) {
    const double v = observation[2 + i];
    const double next_p = observation[i] + kDt * v;  // fixed by the current velocity
    const double toward = next_p > 0.0 ? -1.0 : 1.0;
    // the next velocities from the most braking to the fastest towards the origin
    const double braking = ReachableVelocityNear(model_, v, -toward * 1.0);
    const double fastest = ReachableVelocityNear(model_, v, toward * 1.0);
    auto stops_in_time = [&](double w) {
      return toward * (next_p + StoppingDistance(model_, w)) <= 0.0;
    };
    double w = braking;
    if (stops_in_time(fastest)) {
      w = fastest;
    } else if (stops_in_time(braking)) {
      // bisection for the fastest velocity that still stops before the origin
      double good = braking, bad = fastest;
      for (int k = 0; k < 60; ++k) {
        const double mid = (good + bad) / 2;
        (stops_in_time(mid) ? good : bad) = mid;
      }
      w = good;
    }
    action[i] = std::clamp((w - d * v) / b, -1.0, 1.0) * model_.action_factor;
  }
  return action;
}

std::string OdeProportionalController::name() const {
  return absl::StrFormat("ode_proportional_c0(gain=%g)", gain_);
}

absl::Status OdeProportionalController::Reset(absl::Span<const double> observation,
                                              int episode_steps) {
  return CheckReset("OdeProportionalController", observation, 1, episode_steps);
}

std::vector<double> OdeProportionalController::Act(absl::Span<const double> observation) {
  if (model_.c0 == 0.0) return {0.0, 0.0};
  return {std::clamp(-gain_ * observation[0] / model_.c0, -1.0, 1.0), 0.0};
}

absl::StatusOr<double> LocalSearchReturn(envs::Env& env, uint64_t reset_seed,
                                         const std::vector<std::vector<double>>& actions,
                                         const LocalSearchOptions& options) {
  if (actions.empty() || actions.front().empty()) {
    return absl::InvalidArgumentError("LocalSearchReturn: no actions to start from");
  }
  const size_t steps = actions.size(), dim = actions.front().size();
  // a sequence's score: its return, then -1e-3 per metre of p outside the goal
  auto score = [&](const std::vector<double>& flat) -> absl::StatusOr<std::pair<double, double>> {
    CTXRL_ASSIGN_OR_RETURN(envs::TimeStep ts, env.Reset(reset_seed));
    if (ts.observation.size() < 2) {
      return absl::InvalidArgumentError(
          "LocalSearchReturn: the env's observation has no position [px, py]");
    }
    double episode_return = 0.0, outside = 0.0;
    for (size_t t = 0; t < steps && !ts.last(); ++t) {
      CTXRL_ASSIGN_OR_RETURN(ts, env.Step(absl::MakeConstSpan(flat.data() + t * dim, dim)));
      episode_return += ts.reward;
      outside += std::max(0.0, std::hypot(ts.observation[0], ts.observation[1]) -
                                   envs::DoubleIntegrator::kGoalThreshold);
    }
    return std::make_pair(episode_return, episode_return - 1e-3 * outside);
  };
  std::vector<double> mean;
  for (const std::vector<double>& a : actions) mean.insert(mean.end(), a.begin(), a.end());
  std::vector<double> stddev(mean.size(), options.initial_stddev);
  CTXRL_ASSIGN_OR_RETURN(auto first, score(mean));
  double best_return = first.first;
  std::pair<double, std::vector<double>> incumbent = {first.second, mean};
  Rng rng(options.seed, /*stream=*/17);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    std::vector<std::pair<double, std::vector<double>>> samples = {incumbent};
    for (int k = 0; k < options.population; ++k) {
      std::vector<double> x(mean.size());
      for (size_t j = 0; j < x.size(); ++j) {
        x[j] = std::clamp(mean[j] + stddev[j] * rng.Normal(), -1.0, 1.0);
      }
      CTXRL_ASSIGN_OR_RETURN(auto scored, score(x));
      best_return = std::max(best_return, scored.first);
      samples.emplace_back(scored.second, std::move(x));
    }
    const size_t elites =
        std::min(samples.size(), static_cast<size_t>(std::max(1, options.elites)));
    std::partial_sort(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(elites),
                      samples.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    incumbent = samples.front();
    for (size_t j = 0; j < mean.size(); ++j) {
      double m = 0.0, q = 0.0;
      for (size_t k = 0; k < elites; ++k) m += samples[k].second[j];
      m /= static_cast<double>(elites);
      for (size_t k = 0; k < elites; ++k) {
        q += (samples[k].second[j] - m) * (samples[k].second[j] - m);
      }
      mean[j] = m;
      stddev[j] = std::max(options.min_stddev, std::sqrt(q / static_cast<double>(elites)));
    }
  }
  return best_return;
}

}  // namespace ctxrl::eval::oracle
