#include "envs/vector_env.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/registry.h"

namespace ctxrl::envs {

absl::Span<const double> VectorTimeStep::observation(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_envs) << "observation row " << i << " of " << num_envs;
  return absl::MakeConstSpan(observations)
      .subspan(static_cast<size_t>(i) * static_cast<size_t>(observation_dim),
               static_cast<size_t>(observation_dim));
}

uint64_t EpisodeSeed(uint64_t run_seed, uint64_t set_stream, int index, int64_t episode) {
  return Rng(run_seed, set_stream)
      .Fork(static_cast<uint64_t>(index))
      .Fork(static_cast<uint64_t>(episode))
      .NextU64();
}

absl::StatusOr<std::unique_ptr<VectorEnv>> VectorEnv::Create(absl::string_view env_name,
                                                             std::vector<Context> contexts,
                                                             uint64_t run_seed, uint64_t set_stream,
                                                             VectorEnvOptions options) {
  if (contexts.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("VectorEnv for '", env_name, "' needs at least one context"));
  }
  if (options.num_threads < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("VectorEnv num_threads = ", options.num_threads, "; expected >= 1"));
  }
  std::vector<std::unique_ptr<Env>> envs;
  std::vector<Context> completed;
  for (size_t i = 0; i < contexts.size(); ++i) {
    absl::StatusOr<std::unique_ptr<Env>> env = MakeEnv(env_name);
    if (!env.ok()) return env.status();
    if (absl::Status status = (*env)->SetContext(contexts[i]); !status.ok()) {
      return absl::Status(status.code(), absl::StrCat("VectorEnv instance ", i, " of '", env_name,
                                                      "': ", status.message()));
    }
    completed.push_back((*env)->context());
    envs.push_back(*std::move(env));
  }
  const int threads = std::min(options.num_threads, static_cast<int>(envs.size()));
  return std::unique_ptr<VectorEnv>(
      new VectorEnv(std::move(envs), std::move(completed), run_seed, set_stream, threads));
}

absl::StatusOr<std::unique_ptr<VectorEnv>> VectorEnv::CreateForContextSet(
    absl::string_view env_name, ContextSetKind kind, uint64_t run_seed, VectorEnvOptions options,
    int num_instances) {
  absl::StatusOr<std::vector<Context>> contexts = MakeContextSet(env_name, kind, num_instances);
  if (!contexts.ok()) return contexts.status();
  return Create(env_name, *std::move(contexts), run_seed, static_cast<uint64_t>(kind), options);
}

VectorEnv::VectorEnv(std::vector<std::unique_ptr<Env>> envs, std::vector<Context> contexts,
                     uint64_t run_seed, uint64_t set_stream, int num_threads)
    : envs_(std::move(envs)),
      contexts_(std::move(contexts)),
      run_seed_(run_seed),
      set_stream_(set_stream),
      pool_(num_threads),
      statuses_(envs_.size()),
      types_(envs_.size()) {
  const size_t n = envs_.size();
  timestep_.num_envs = static_cast<int>(n);
  timestep_.observation_dim = spec().observation.dim;
  timestep_.observations.assign(n * static_cast<size_t>(timestep_.observation_dim), 0.0);
  timestep_.rewards.assign(n, 0.0);
  timestep_.discounts.assign(n, 1.0);
  timestep_.terminated.assign(n, 0);
  timestep_.truncated.assign(n, 0);
}

std::vector<double> VectorEnv::ContextMatrix() const {
  std::vector<double> matrix;
  matrix.reserve(contexts_.size() * spec().context_parameters.size());
  for (const Context& context : contexts_) {
    // contexts_ are completed: every parameter, in spec order
    for (const auto& entry : context.values) matrix.push_back(entry.second);
  }
  return matrix;
}

const Env& VectorEnv::env(int i) const {
  CTXRL_CHECK(i >= 0 && i < num_envs()) << "VectorEnv instance " << i << " of " << num_envs();
  return *envs_[static_cast<size_t>(i)];
}

absl::Status VectorEnv::RunAll(const std::function<absl::StatusOr<TimeStep>(int)>& fn) {
  const size_t dim = static_cast<size_t>(timestep_.observation_dim);
  // each instance writes only its own row and status slot
  pool_.ParallelFor(num_envs(), [&](int i) {
    const size_t k = static_cast<size_t>(i);
    absl::StatusOr<TimeStep> ts = fn(i);
    if (!ts.ok()) {
      statuses_[k] = ts.status();
      return;
    }
    if (ts->observation.size() != dim) {
      statuses_[k] = absl::InternalError(
          absl::StrCat("observation has ", ts->observation.size(), " elements; spec says ", dim));
      return;
    }
    statuses_[k] = absl::OkStatus();
    std::copy(ts->observation.begin(), ts->observation.end(),
              timestep_.observations.begin() + static_cast<std::ptrdiff_t>(k * dim));
    timestep_.rewards[k] = ts->reward;
    timestep_.discounts[k] = ts->discount;
    timestep_.terminated[k] = ts->terminated ? 1 : 0;
    timestep_.truncated[k] = ts->truncated ? 1 : 0;
    types_[k] = ts->type;
  });

  running_ = false;
  for (size_t i = 0; i < envs_.size(); ++i) {
    if (!statuses_[i].ok()) {
      return absl::Status(statuses_[i].code(),
                          absl::StrCat("VectorEnv instance ", i, " (", spec().name, " ",
                                       contexts_[i].ToString(), "): ", statuses_[i].message()));
    }
  }
  for (size_t i = 1; i < envs_.size(); ++i) {
    if (types_[i] != types_[0]) {
      return absl::InternalError(absl::StrCat(
          "VectorEnv instances of ", spec().name, " are out of step: instance 0 is at a '",
          StepTypeName(types_[0]), "' step, instance ", i, " at a '", StepTypeName(types_[i]),
          "' step; VectorEnv needs fixed-length episodes"));
    }
  }
  timestep_.type = types_[0];
  running_ = !timestep_.last();
  return absl::OkStatus();
}

absl::Status VectorEnv::Reset() {
  const int64_t episode = episode_++;
  std::vector<uint64_t> seeds(envs_.size());
  for (size_t i = 0; i < seeds.size(); ++i) {
    seeds[i] = EpisodeSeed(run_seed_, set_stream_, static_cast<int>(i), episode);
  }
  return ResetWithSeeds(seeds);
}

absl::Status VectorEnv::ResetWithSeeds(absl::Span<const uint64_t> seeds) {
  if (seeds.size() != envs_.size()) {
    return absl::InvalidArgumentError(absl::StrCat("ResetWithSeeds got ", seeds.size(),
                                                   " seeds for ", envs_.size(), " instances"));
  }
  replay_.reset = true;
  replay_.reset_seeds.assign(seeds.begin(), seeds.end());
  replay_.actions.clear();
  return RunAll(
      [&](int i) { return envs_[static_cast<size_t>(i)]->Reset(seeds[static_cast<size_t>(i)]); });
}

absl::Status VectorEnv::Step(absl::Span<const double> actions) {
  const size_t dim = static_cast<size_t>(spec().action.dim);
  if (actions.size() != envs_.size() * dim) {
    return absl::InvalidArgumentError(
        absl::StrCat("VectorEnv actions for ", spec().name, " have ", actions.size(),
                     " elements; expected ", envs_.size(), " x ", dim, " = ", envs_.size() * dim));
  }
  if (!running_) {
    return absl::FailedPreconditionError(
        absl::StrCat("VectorEnv Step for ", spec().name,
                     " before Reset, after the last step or after an error; call Reset first"));
  }
  replay_.actions.insert(replay_.actions.end(), actions.begin(), actions.end());
  return RunAll([&](int i) {
    return envs_[static_cast<size_t>(i)]->Step(actions.subspan(static_cast<size_t>(i) * dim, dim));
  });
}

VectorEnvState VectorEnv::State() const {
  VectorEnvState state = replay_;
  state.episodes_started = episode_;
  return state;
}

absl::Status VectorEnv::Restore(const VectorEnvState& state) {
  const size_t step_size = envs_.size() * static_cast<size_t>(spec().action.dim);
  if (state.episodes_started < 0 ||
      (state.reset && state.reset_seeds.size() != envs_.size()) ||
      state.actions.size() % step_size != 0 || (!state.reset && !state.actions.empty())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "VectorEnv state for ", spec().name, " does not fit ", envs_.size(), " instances: ",
        state.reset_seeds.size(), " reset seeds, ", state.actions.size(),
        " action values (steps of ", step_size, ")"));
  }
  running_ = false;
  replay_ = VectorEnvState();
  if (state.reset) {
    CTXRL_RETURN_IF_ERROR(ResetWithSeeds(state.reset_seeds));
    for (size_t k = 0; k < state.actions.size(); k += step_size) {
      CTXRL_RETURN_IF_ERROR(Step(absl::MakeConstSpan(&state.actions[k], step_size)));
    }
  }
  episode_ = state.episodes_started;
  return absl::OkStatus();
}

}  // namespace ctxrl::envs
