#include "rl/run_state_store.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/checksummed_file.h"
#include "base/status_macros.h"
#include "envs/vector_env.h"

namespace ctxrl::rl {
namespace {

constexpr char kRunStateFormat[] = "ctxrl.rl.RunState/1";

nn::StreamState ToProto(const Rng& rng) {
  nn::StreamState state;
  state.set_key(rng.key());
  state.set_counter(rng.counter());
  return state;
}

// Removes the temporaries a write of `path` killed midway left (base/file_io.h names them
// path + ".tmp.<pid>.<n>").
void RemoveStaleTemporaries(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string prefix = p.filename().string() + ".tmp.";
  std::error_code error;
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : ".";
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (absl::StartsWith(entry.path().filename().string(), prefix)) {
      std::filesystem::remove(entry.path(), error);
    }
  }
}

// A run key's first line (env, method, seed) and its config text.
std::pair<absl::string_view, absl::string_view> SplitRunKey(absl::string_view key) {
  const size_t newline = std::min(key.find('\n'), key.size());
  return {key.substr(0, newline), key.substr(std::min(newline + 1, key.size()))};
}

}  // namespace

std::string WithoutExecutionBlock(absl::string_view config_text) {
  std::vector<absl::string_view> kept;
  bool in_block = false;
  for (absl::string_view line : absl::StrSplit(config_text, '\n')) {
    if (!in_block && line == "execution {") {
      in_block = true;
    } else if (in_block) {
      in_block = line != "}";
    } else {
      kept.push_back(line);
    }
  }
  return absl::StrJoin(kept, "\n");
}

std::string RunKey(const results::RunResult& result) {
  return absl::StrCat(result.env(), " / ", result.method(), " / seed ", result.seed(), "\n",
                      result.config_text());
}

absl::StatusOr<RunState> CaptureRunState(const RunStateFields& fields, int64_t next_step,
                                         const results::RunResult& result) {
  RunState state;
  state.set_run_key(RunKey(result));
  state.set_next_step(next_step);
  CTXRL_ASSIGN_OR_RETURN(*state.mutable_agent(), fields.agent->SaveState());
  fields.replay->SaveState(state.mutable_replay());
  const ActingEnv& train = *fields.train;
  const envs::VectorEnvState env = train.env->State();
  VectorEnvStateProto* env_state = state.mutable_train()->mutable_env();
  env_state->set_episodes_started(env.episodes_started);
  env_state->set_reset(env.reset);
  env_state->mutable_reset_seeds()->Add(env.reset_seeds.begin(), env.reset_seeds.end());
  env_state->mutable_actions()->Add(env.actions.begin(), env.actions.end());
  train.windows->SaveState(state.mutable_train()->mutable_windows());
  state.mutable_train()->set_at_start(train.at_start.data(), train.at_start.size());
  for (int64_t started : *fields.evaluation_episodes_started) {
    state.add_evaluation_episodes_started(started);
  }
  *state.mutable_sampler() = ToProto(*fields.sampler);
  *state.mutable_random_actions() = ToProto(*fields.random_actions);
  state.mutable_episode_returns()->Add(fields.episode_returns->begin(),
                                       fields.episode_returns->end());
  state.set_curve_sum(*fields.curve_sum);
  state.set_curve_count(*fields.curve_count);
  *state.mutable_result() = result;
  return state;
}

absl::Status RestoreRunState(const RunState& state, const RunStateFields& fields) {
  CTXRL_RETURN_IF_ERROR(fields.agent->LoadState(state.agent(), "the run state's agent"));
  CTXRL_RETURN_IF_ERROR(fields.replay->RestoreState(state.replay()));
  ActingEnv& train = *fields.train;
  const VectorEnvStateProto& env_state = state.train().env();
  envs::VectorEnvState env;
  env.episodes_started = env_state.episodes_started();
  env.reset = env_state.reset();
  env.reset_seeds.assign(env_state.reset_seeds().begin(), env_state.reset_seeds().end());
  env.actions.assign(env_state.actions().begin(), env_state.actions().end());
  CTXRL_RETURN_IF_ERROR(train.env->Restore(env));
  CTXRL_RETURN_IF_ERROR(train.windows->RestoreState(state.train().windows()));
  const int n = train.env->num_envs();
  std::vector<int64_t>& evaluation_episodes_started = *fields.evaluation_episodes_started;
  if (state.train().at_start().size() != static_cast<size_t>(n) ||
      state.episode_returns_size() != n ||
      state.evaluation_episodes_started_size() !=
          static_cast<int>(evaluation_episodes_started.size())) {
    return absl::InvalidArgumentError(
        absl::StrCat("the run state has ", state.train().at_start().size(), " episode flags, ",
                     state.episode_returns_size(), " running returns and ",
                     state.evaluation_episodes_started_size(), " evaluation envs; this run has ", n,
                     ", ", n, " and ", evaluation_episodes_started.size()));
  }
  train.at_start.assign(state.train().at_start().begin(), state.train().at_start().end());
  evaluation_episodes_started.assign(state.evaluation_episodes_started().begin(),
                                     state.evaluation_episodes_started().end());
  *fields.sampler = Rng::FromState(state.sampler().key(), state.sampler().counter());
  *fields.random_actions =
      Rng::FromState(state.random_actions().key(), state.random_actions().counter());
  fields.episode_returns->assign(state.episode_returns().begin(), state.episode_returns().end());
  *fields.curve_sum = state.curve_sum();
  *fields.curve_count = state.curve_count();
  return absl::OkStatus();
}

absl::StatusOr<RunStateStore> RunStateStore::Open(const std::string& path) {
  CTXRL_ASSIGN_OR_RETURN(
      FileLock lock, FileLock::Acquire(path + ".lock", absl::StrCat("the run state '", path, "'")));
  RemoveStaleTemporaries(path);
  return RunStateStore(path, std::move(lock));
}

absl::StatusOr<size_t> RunStateStore::Save(const RunState& state) {
  std::string bytes;
  if (!state.SerializeToString(&bytes)) {
    return absl::InternalError(absl::StrCat("cannot serialise the run state for '", path_, "'"));
  }
  // keep the previous state until the new one is on disk: a kill between the two renames
  // leaves only ".prev", which LoadNewest falls back to
  if (std::filesystem::exists(path_)) {
    std::error_code error;
    std::filesystem::rename(path_, path_ + ".prev", error);
    if (error) {
      return absl::InternalError(
          absl::StrCat("cannot move '", path_, "' to '", path_, ".prev': ", error.message()));
    }
  }
  CTXRL_RETURN_IF_ERROR(WriteChecksummedFile(path_, kRunStateFormat, bytes));
  return bytes.size();
}

absl::StatusOr<std::optional<StoredRunState>> RunStateStore::LoadNewest(
    const std::string& run_key, const ConfigKey& config_key) {
  for (const std::string& path : {path_, path_ + ".prev"}) {
    if (!std::filesystem::exists(path)) continue;
    absl::StatusOr<std::string> bytes = ReadChecksummedFile(path, kRunStateFormat);
    StoredRunState stored;
    if (bytes.ok() && !stored.state.ParseFromString(*bytes)) {
      bytes = absl::DataLossError(absl::StrCat("'", path, "' does not parse as a run state"));
    }
    if (!bytes.ok()) {
      if (bytes.status().code() != absl::StatusCode::kDataLoss) return bytes.status();
      // always said, progress bar or not: the run loses the work since the previous state
      std::fprintf(stderr, "passing over a damaged run state: %s\n",
                   std::string(bytes.status().message()).c_str());
      // gone, so that the next save does not rotate it over the good previous state
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
      continue;
    }
    // the key as saved (its whole config); execution fields may differ (another
    // gemm_threads, say), and an older binary wrote its config in an older format
    const auto [theirs, their_config] = SplitRunKey(stored.state.run_key());
    const auto [ours, our_config] = SplitRunKey(run_key);
    if (theirs != ours || config_key(their_config) != config_key(our_config)) {
      return absl::FailedPreconditionError(
          absl::StrCat("'", path, "' holds the state of another run (", theirs,
                       theirs == ours ? ", another config" : "",
                       "); remove it, or write this run elsewhere"));
    }
    stored.path = path;
    return std::optional<StoredRunState>(std::move(stored));
  }
  return std::nullopt;
}

absl::Status RemoveRunState(const std::string& state_path) {
  RemoveStaleTemporaries(state_path);
  for (const std::string& path : {state_path, state_path + ".prev", state_path + ".lock"}) {
    std::error_code error;
    std::filesystem::remove(path, error);
    if (error) {
      return absl::InternalError(absl::StrCat("cannot remove '", path, "': ", error.message()));
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::rl
