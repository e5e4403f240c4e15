// oracle_aer: the oracle ceiling of DI, DI-friction and ODE (docs/oracle.md).
//
//   bazel run //eval/oracle:oracle_aer -- [--envs=di,di_friction,ode] [--seed=0]
//       [--evaluation=20] [--warm_up=true] [--episodes=10] [--out=FILE]
//       [--alternatives] [--local_search=0]
//
// For each env and context set (train, eval_in, eval_out) it plays the env's oracle
// (eval/oracle/oracle.h), told each context, on the start states of evaluation --evaluation of
// a run with seed --seed (eval/oracle/evaluation.h), and prints the AER. With --out the scores
// are written atomically as an OracleScores in text format (eval/oracle/oracle.proto), headed
// by a comment naming the command. --alternatives also scores the simpler controllers of
// eval/oracle/alternatives.h (gains tuned on the train set) and, for DI, the reachability upper
// bound; --local_search=N runs the local search on the first episode of the first N contexts
// of each DI set, reporting how often it beat the oracle. Relative paths are taken from the
// directory `bazel run` was started in. Exit status 0 done, 2 bad input, 1 failure
// (base/command_line.h).
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/ode.h"
#include "envs/registry.h"
#include "eval/oracle/alternatives.h"
#include "eval/oracle/double_integrator_oracle.h"
#include "eval/oracle/evaluation.h"
#include "eval/oracle/ode_oracle.h"
#include "eval/oracle/oracle.h"
#include "eval/oracle/oracle.pb.h"
#include "eval/oracle/oracle_scores.h"
#include "results/scoring.h"

ABSL_FLAG(std::string, envs, "di,di_friction,ode", "Comma-separated envs with an oracle.");
ABSL_FLAG(uint64_t, seed, 0, "The run seed whose evaluation episodes are replayed.");
ABSL_FLAG(int, evaluation, 20,
          "0-based index of the run's evaluation (20: step 100 000 of the default schedule).");
ABSL_FLAG(bool, warm_up, true,
          "The learner plays a warm-up rollout before each episode (2 resets per episode: "
          "methods with a context window); false: 1 reset (DR, Concat, DA).");
ABSL_FLAG(int, episodes, 10, "Evaluation episodes per context (EvaluationConfig.episodes).");
ABSL_FLAG(std::string, out, "", "Write the OracleScores here (text format); empty: print only.");
ABSL_FLAG(bool, alternatives, false,
          "Also score the simpler controllers and (DI) the reachability upper bound.");
ABSL_FLAG(int, local_search, 0,
          "Local-search the first episode of this many contexts per DI set (0: none).");

namespace ctxrl::eval::oracle {
namespace {

struct Candidate {
  std::string label;
  ControllerFactory make;
};

// The PD laws the tuning chooses from (DI and DI-friction).
std::vector<Candidate> PdFamily() {
  std::vector<Candidate> family;
  for (double kp : {1.0, 2.0, 4.0, 8.0, 16.0, 32.0}) {
    for (double kd : {1.0, 2.0, 4.0, 8.0, 16.0}) {
      family.push_back({absl::StrFormat("di_pd(kp=%g,kd=%g)", kp, kd),
                        [kp, kd](const std::string& env, const envs::Context& context)
                            -> absl::StatusOr<std::unique_ptr<Controller>> {
                          CTXRL_ASSIGN_OR_RETURN(const DoubleIntegratorModel model,
                                                 DoubleIntegratorModelFor(env, context));
                          return std::make_unique<DoubleIntegratorPdController>(model, kp, kd);
                        }});
    }
  }
  return family;
}

// The c0-only proportional laws the tuning chooses from (ODE); the last has gain 1 / dt.
std::vector<Candidate> OdeProportionalFamily() {
  std::vector<Candidate> family;
  for (double gain : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 1.0 / envs::Ode::kDt}) {
    family.push_back({absl::StrFormat("ode_proportional_c0(gain=%g)", gain),
                      [gain](const std::string& env, const envs::Context& context)
                          -> absl::StatusOr<std::unique_ptr<Controller>> {
                        CTXRL_ASSIGN_OR_RETURN(const OdeModel model, OdeModelFor(env, context));
                        return std::make_unique<OdeProportionalController>(model, gain);
                      }});
  }
  return family;
}

ControllerFactory Zero() {
  return
      [](const std::string&, const envs::Context&) -> absl::StatusOr<std::unique_ptr<Controller>> {
        return std::make_unique<ZeroController>(2);
      };
}

ControllerFactory BangBang() {
  return [](const std::string& env,
            const envs::Context& context) -> absl::StatusOr<std::unique_ptr<Controller>> {
    CTXRL_ASSIGN_OR_RETURN(const DoubleIntegratorModel model,
                           DoubleIntegratorModelFor(env, context));
    return std::make_unique<DoubleIntegratorBangBangController>(model);
  };
}

ControllerFactory SquareBox() {
  return [](const std::string& env,
            const envs::Context& context) -> absl::StatusOr<std::unique_ptr<Controller>> {
    CTXRL_ASSIGN_OR_RETURN(const DoubleIntegratorModel model,
                           DoubleIntegratorModelFor(env, context));
    DoubleIntegratorOracleOptions options;
    options.square_box = true;
    return std::make_unique<DoubleIntegratorOracle>(model, options);
  };
}

// The family member with the best train-set AER.
absl::StatusOr<Candidate> Tune(const std::string& env, const std::vector<Candidate>& family,
                               const EvaluationProtocol& protocol) {
  const Candidate* best = nullptr;
  double best_aer = -1.0;
  for (const Candidate& candidate : family) {
    CTXRL_ASSIGN_OR_RETURN(
        const SetReturns set,
        EvaluateContextSet(env, envs::ContextSetKind::kTrain, protocol, candidate.make));
    if (set.aer > best_aer) {
      best_aer = set.aer;
      best = &candidate;
    }
  }
  return *best;
}

// The mean over contexts of the mean upper bound of each context's evaluation episodes.
absl::StatusOr<double> UpperBoundAer(const std::string& env, envs::ContextSetKind kind,
                                     const EvaluationProtocol& protocol) {
  CTXRL_ASSIGN_OR_RETURN(std::vector<envs::Context> contexts, envs::MakeContextSet(env, kind));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> instance, envs::MakeEnv(env));
  std::vector<double> means;
  for (size_t i = 0; i < contexts.size(); ++i) {
    CTXRL_RETURN_IF_ERROR(instance->SetContext(contexts[i]));
    CTXRL_ASSIGN_OR_RETURN(const DoubleIntegratorModel model,
                           DoubleIntegratorModelFor(env, contexts[i]));
    double sum = 0.0;
    for (int e = 0; e < protocol.episodes_per_context; ++e) {
      CTXRL_ASSIGN_OR_RETURN(const envs::TimeStep ts,
                             instance->Reset(EvaluationEpisodeSeed(
                                 protocol, static_cast<uint64_t>(kind), static_cast<int>(i), e)));
      sum += DoubleIntegratorReturnUpperBound(model, ts.observation,
                                              instance->spec().max_episode_steps);
    }
    means.push_back(sum / protocol.episodes_per_context);
  }
  return results::AverageEpisodicReturn(means);
}

// Local search from the oracle's first episode of the first `contexts` contexts of a DI set:
// how many of them it improved, and by how much in total.
absl::Status LocalSearch(const std::string& env, envs::ContextSetKind kind,
                         const EvaluationProtocol& protocol, int contexts_to_search) {
  CTXRL_ASSIGN_OR_RETURN(std::vector<envs::Context> contexts, envs::MakeContextSet(env, kind));
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::Env> instance, envs::MakeEnv(env));
  int improved = 0, searched = 0;
  double gain = 0.0;
  for (int i = 0; i < contexts_to_search && i < static_cast<int>(contexts.size()); ++i) {
    CTXRL_RETURN_IF_ERROR(instance->SetContext(contexts[static_cast<size_t>(i)]));
    CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<Controller> oracle,
                           MakeOracleController(env, instance->context()));
    const uint64_t seed = EvaluationEpisodeSeed(protocol, static_cast<uint64_t>(kind), i, 0);
    CTXRL_ASSIGN_OR_RETURN(envs::TimeStep ts, instance->Reset(seed));
    CTXRL_RETURN_IF_ERROR(oracle->Reset(ts.observation, instance->spec().max_episode_steps));
    std::vector<std::vector<double>> actions;
    double oracle_return = 0.0;
    while (!ts.last()) {
      actions.push_back(oracle->Act(ts.observation));
      CTXRL_ASSIGN_OR_RETURN(ts, instance->Step(actions.back()));
      oracle_return += ts.reward;
    }
    LocalSearchOptions options;
    options.seed = static_cast<uint64_t>(i);
    CTXRL_ASSIGN_OR_RETURN(const double best, LocalSearchReturn(*instance, seed, actions, options));
    ++searched;
    if (best > oracle_return) {
      ++improved;
      gain += best - oracle_return;
    }
  }
  std::printf("  %-12s %-9s local search beat the oracle in %d of %d episodes (total +%g)\n",
              env.c_str(), envs::ContextSetKindName(kind), improved, searched, gain);
  return absl::OkStatus();
}

absl::Status PrintAlternatives(const std::vector<std::string>& env_names,
                               const EvaluationProtocol& protocol, int local_search) {
  for (const std::string& env : env_names) {
    const bool di = env != "ode";
    std::vector<Candidate> candidates = {{"zero", Zero()}};
    if (di) {
      CTXRL_ASSIGN_OR_RETURN(const Candidate pd, Tune(env, PdFamily(), protocol));
      candidates.push_back(pd);
      candidates.push_back({"di_bang_bang_to_origin", BangBang()});
      candidates.push_back({"di_reachability_planner_square_box", SquareBox()});
    } else {
      CTXRL_ASSIGN_OR_RETURN(const Candidate proportional,
                             Tune(env, OdeProportionalFamily(), protocol));
      candidates.push_back(proportional);
      candidates.push_back({absl::StrFormat("ode_proportional_c0(gain=%g)", 1.0 / envs::Ode::kDt),
                            OdeProportionalFamily().back().make});
    }
    candidates.push_back({"oracle", MakeOracleController});
    std::printf("\n%s: AER per set (alternatives' gains tuned on train)\n", env.c_str());
    std::printf("  %-40s %9s %9s %9s\n", "controller", "train", "eval_in", "eval_out");
    for (const Candidate& candidate : candidates) {
      std::string line = absl::StrFormat("  %-40s", candidate.label);
      for (envs::ContextSetKind kind : envs::kAllContextSetKinds) {
        CTXRL_ASSIGN_OR_RETURN(const SetReturns set,
                               EvaluateContextSet(env, kind, protocol, candidate.make));
        absl::StrAppendFormat(&line, " %9.2f", set.aer);
      }
      std::printf("%s\n", line.c_str());
    }
    if (di) {
      std::string line = absl::StrFormat("  %-40s", "upper bound (reachability)");
      for (envs::ContextSetKind kind : envs::kAllContextSetKinds) {
        CTXRL_ASSIGN_OR_RETURN(const double bound, UpperBoundAer(env, kind, protocol));
        absl::StrAppendFormat(&line, " %9.2f", bound);
      }
      std::printf("%s\n", line.c_str());
      if (local_search > 0) {
        for (envs::ContextSetKind kind : envs::kAllContextSetKinds) {
          CTXRL_RETURN_IF_ERROR(LocalSearch(env, kind, protocol, local_search));
        }
      }
    }
  }
  return absl::OkStatus();
}

absl::Status Run() {
  const std::vector<std::string> env_names =
      absl::StrSplit(absl::GetFlag(FLAGS_envs), ',', absl::SkipEmpty());
  if (env_names.empty()) return absl::InvalidArgumentError("--envs names no env");
  EvaluationProtocol protocol;
  protocol.run_seed = absl::GetFlag(FLAGS_seed);
  protocol.evaluation_index = absl::GetFlag(FLAGS_evaluation);
  protocol.warm_up = absl::GetFlag(FLAGS_warm_up);
  protocol.episodes_per_context = absl::GetFlag(FLAGS_episodes);
  CTXRL_RETURN_IF_ERROR(ValidateEvaluationProtocol(protocol));
  if (absl::GetFlag(FLAGS_local_search) < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--local_search must be >= 0, got ", absl::GetFlag(FLAGS_local_search)));
  }

  CTXRL_ASSIGN_OR_RETURN(const OracleScores scores, MeasureOracleScores(env_names, protocol));
  std::printf(
      "oracle AER: run seed %llu, evaluation %d, %d reset(s) per episode, %d episodes "
      "per context\n",
      static_cast<unsigned long long>(protocol.run_seed), protocol.evaluation_index,
      protocol.warm_up ? 2 : 1, protocol.episodes_per_context);
  std::printf("  %-12s %-9s %9s  %s\n", "env", "set", "AER", "controller");
  for (const OracleRow& row : scores.rows()) {
    std::printf("  %-12s %-9s %9.3f  %s\n", row.env().c_str(),
                results::ContextSetName(row.set()).c_str(), row.aer(), row.controller().c_str());
  }
  if (absl::GetFlag(FLAGS_alternatives) || absl::GetFlag(FLAGS_local_search) > 0) {
    CTXRL_RETURN_IF_ERROR(
        PrintAlternatives(env_names, protocol, absl::GetFlag(FLAGS_local_search)));
  }

  if (!absl::GetFlag(FLAGS_out).empty()) {
    const std::string command = absl::StrFormat(
        "Written by: bazel run //eval/oracle:oracle_aer -- --envs=%s --seed=%d --evaluation=%d "
        "--warm_up=%s --episodes=%d --out=%s",
        absl::StrJoin(env_names, ","), protocol.run_seed, protocol.evaluation_index,
        protocol.warm_up ? "true" : "false", protocol.episodes_per_context,
        absl::GetFlag(FLAGS_out));
    const std::string header = absl::StrCat(
        command,
        "\nThe oracle's AER per env and context set (docs/oracle.md): controllers told "
        "the true context,\non the start states of evaluation ",
        protocol.evaluation_index, " of a run with seed ", protocol.run_seed, " (",
        protocol.warm_up ? 2 : 1, " reset(s) per episode).");
    const std::string path = CommandLinePath(absl::GetFlag(FLAGS_out));
    CTXRL_RETURN_IF_ERROR(WriteOracleScores(scores, path, header));
    std::printf("wrote %s\n", path.c_str());
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval::oracle

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "oracle_aer",
                        "the AER of controllers told the context (DI, DI-friction, ODE) on the "
                        "learners' evaluation episodes; usage: oracle_aer [--envs=di,ode] "
                        "[--out=FILE]",
                        ctxrl::eval::oracle::Run);
}
